// One complete render of a loaded scene as the command line asks for it: picks the
// integrator and RRS policy, runs the render loop under the budget, and returns the film
// and statistics. Used by the `ears` command and by tests and benchmarks.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "render/film.h"
#include "render/render_loop.h"

namespace ears {

class Scene;

struct SessionOptions {
    std::optional<int> spp;           // overrides the scene's sample count
    std::optional<double> seconds;    // time budget (overrides spp unless both are given)
    std::optional<std::string> rrs;   // overrides the scene's rrsStrategy / "classic"
    std::optional<int> rrDepth;
    std::optional<int> maxDepth;
    std::optional<std::string> integrator;
    uint64_t seed = 0;
    int threads = 0;                  // 0 = all cores (the caller sets TBB's limit)
    bool auxiliary = false;           // albedo + normal layers
    bool varianceLayer = false;
    bool progress = false;            // progress bar on stderr
};

struct SessionResult {
    std::unique_ptr<Film> film;
    RenderRun run;
    nlohmann::json stats;
};

// Throws InputError for bad option values (unknown RRS name, ...).
SessionResult runRenderSession(const Scene& scene, const SessionOptions& options,
                               const std::atomic<bool>* cancel);

// The policy names accepted by --rrs / rrsStrategy, for help texts.
std::string rrsNamesHelp();

}  // namespace ears
