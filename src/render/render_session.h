// One complete render of a loaded scene as the command line asks for it: picks the
// integrator and RRS policy, runs the render loop (plain passes, or the learning loop for
// EARS/ADRRS) under the budget, and returns the images and statistics. Used by the `ears`
// command, the comparison tool, tests and benchmarks.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "render/film.h"
#include "render/learning_render.h"
#include "render/render_loop.h"
#include "render/render_report.h"

namespace ears {

class Scene;
class ProcessGroup;

struct SessionOptions {
    std::optional<int> spp;          // overrides the scene's sample count
    std::optional<double> seconds;   // time budget (overrides the scene's)
    std::optional<std::string> rrs;  // overrides the scene's rrsStrategy / "classic"
    // Per vertex kind (--rrs-surface, --rrs-medium); each defaults to the method above.
    std::optional<std::string> rrsSurface, rrsMedium;
    std::optional<int> rrDepth;
    std::optional<int> maxDepth;
    std::optional<std::string> integrator;
    std::optional<float> splittingMin, splittingMax;
    std::optional<int> outlierRejection;
    std::optional<double> memoryCapMiB;
    std::optional<double> cacheHistory;         // weight of earlier iterations' cache statistics
    std::optional<bool> withinVertexVariance;   // --split-variance within (true) / bin (false)
    std::optional<bool> splitRoundingModelled;  // --split-rounding model (true) / ignore (false)
    std::optional<double> imageFactorScale;     // --image-factor-scale (RrsParams)
    std::optional<uint64_t> seed;               // default: the scene's sampler seed
    std::optional<std::string> lightSampling;   // --light-sampling mis | nee | bsdf
    std::optional<std::string> factorControl;   // --factor-control guarded | paper
    std::optional<std::string> relativeError;   // --relative-error relmse | offset
    std::optional<int> mediumBins;              // --medium-bins 1 | 4 | 16 (default: by phase)
    std::optional<bool> adaptiveMediumPooling;  // --medium-bin-pooling adaptive | off
    std::optional<std::string> cost;            // --cost rays | work
    // --min-iteration-samples: the fewest camera samples of a learning iteration under an
    // spp budget (default kMinIterationSamples, render/learning_render.h).
    std::optional<long long> minIterationSamples;
    // --ears-start-depth: the first depth at which EARS decides (default RrsParams' 2; the
    // authors' 1).
    std::optional<int> earsStartDepth;
    std::optional<uint64_t> earsMinSamples;  // RrsParams::minDecisionSamples
    // The samples a statistics-cache bin needs to be used (RrsParams::usableThreshold): for
    // tests, whose small renders would otherwise decide from the coarsest nodes only.
    std::optional<uint64_t> cacheUsableThreshold;
    std::optional<uint64_t> cacheSplitThreshold;  // RrsParams::splitThreshold
    std::optional<uint64_t> cacheEarlyUse;        // RrsParams::earlyUseMinSamples
    CheckpointRequest checkpoints;                // --checkpoints: images at these times
    int threads = 0;                              // for the report; the caller sets TBB's limit
    bool auxiliary = false;                       // albedo + normal layers
    bool varianceLayer = false;
    bool factorMaps = false;  // false-colour RRS factor maps at depths 1..3
    bool progress = false;    // progress bar on stderr
    // Benchmarks only: run the volumetric integrator even without media (to measure what
    // the automatic choice of the surface integrator saves).
    bool forceVolumetricIntegrator = false;
    // The processes rendering this image together (MPI ranks; src/mpi/), null for this
    // process alone. Every process runs the session with the same options; each renders
    // its share, and every process returns the whole image and the pooled statistics.
    const ProcessGroup* group = nullptr;
};

// `ears reference` renders with the scene's seed plus this offset unless --seed is given: a
// reference that reuses the random sequence of the renders it judges shares their first
// samples, so their measured error shrinks (classic RR at 853 of 2048 shared spp measured
// relMSE 0.0094, against 0.018 for 840 spp and an independent reference).
constexpr uint64_t kReferenceSeedOffset = 0x9E3779B97F4A7C15ULL;

struct SessionResult {
    // The plain loop's film (per-pixel counts and variances); null for learning methods,
    // whose image is a merge of iterations.
    std::unique_ptr<Film> film;
    RenderImages images;
    RenderRun run;
    std::vector<IterationRecord> iterations;  // learning methods only
    nlohmann::json stats;
};

// Throws InputError for the option values runRenderSession would refuse (an unknown RRS
// method or integrator, splitting limits, medium bins, ...), before any work: so that
// processes rendering together can agree on a bad option before their first collective.
void checkSessionOptions(const Scene& scene, const SessionOptions& options);

// Throws InputError for bad option values (checkSessionOptions).
SessionResult runRenderSession(const Scene& scene, const SessionOptions& options,
                               const std::atomic<bool>* cancel);

// The method of a session: --rrs (or the scene's `sceneDefault`), with --rrs-surface and
// --rrs-medium replacing its surface or medium part ("S/M" names a pair).
std::string sessionRrsName(const SessionOptions& options, const std::string& sceneDefault);

// The policy names accepted by --rrs / rrsStrategy, for help texts.
std::string rrsNamesHelp();

// The per-iteration table of a learning render, as printed on the terminal.
std::string iterationTable(const std::vector<IterationRecord>& iterations);

}  // namespace ears
