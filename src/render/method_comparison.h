// Equal-time (or equal-spp) comparison of RRS methods on one scene against a reference:
// the start of "run time against error". Used by `ears compare` and tests/bench.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"
#include "render/render_session.h"

namespace ears {

class Scene;

struct ComparisonRow {
    std::string method;
    double seconds = 0;
    double spp = 0;
    double raysPerSecond = 0;
    double meanCost = 0;  // rays per camera sample
    double relMse = 0;
    double mse = 0;  // plain mean squared error over every pixel and channel
    double speedup = 1;
    // relMSE of the image at each --checkpoints time (what a render stopped then outputs).
    struct Point {
        double target, seconds, spp, relMse;
    };
    std::vector<Point> checkpoints;  // relative to the baseline: (relMSE x time) ratio
};

struct ComparisonOptions {
    std::vector<std::string> methods;
    std::string baseline = "classic";  // speed-ups are relative to it (first method if absent)
    SessionOptions session;            // budget, seed, depth... shared by every method
    std::string outputStem;            // when set: <stem>_<method>.exr per method
    std::vector<double> checkpoints;   // seconds: relMSE over time
};

// What `method` renders in the comparison: the method with the session's --rrs-surface and
// --rrs-medium applied, canonical.
std::string comparedMethodName(const ComparisonOptions& options, const std::string& method);
// Throws InputError if two of the methods would render the same thing.
void checkComparedMethods(const ComparisonOptions& options);

// Renders the scene once per method (after checkComparedMethods) and measures relMSE
// against `reference`. Speed-up is
// the inverse ratio of relMSE x seconds (so equal-time and equal-spp runs are both fair).
std::vector<ComparisonRow> compareMethods(const Scene& scene, const Image& reference,
                                          const ComparisonOptions& options,
                                          const std::atomic<bool>* cancel);

std::string comparisonTable(const std::vector<ComparisonRow>& rows);
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);
nlohmann::json comparisonJson(const std::vector<ComparisonRow>& rows);

}  // namespace ears
