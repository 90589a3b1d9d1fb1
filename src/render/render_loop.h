// The render loop: full-image passes of one sample per pixel, in parallel over tiles,
// until the sample or time budget is used or the render is cancelled (Ctrl-C).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/image.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/render_stats.h"
#include "rrs/image_statistics.h"

namespace ears {

class Scene;
class SampleOverheadMeter;

struct RenderBudget {
    int spp = 0;         // samples per pixel; 0 = no spp limit
    double seconds = 0;  // wall-clock limit; 0 = no time limit
    // Check the time limit only between passes and always finish at least one: learning
    // iterations need whole 1-spp passes (every pixel gets the same number of samples).
    bool wholePasses = false;
};

struct PassOptions {
    uint64_t seed = 0;
    // Largest tile edge in pixels; smaller tiles are used when the image has too few of
    // this size to keep every worker busy (tileEdgeFor).
    int tileSize = 32;
    // Albedo and normal per sample. renderLearning reads it as "the user wants the layers":
    // it then gathers them in every pre-training iteration, not only until the denoiser has
    // enough.
    bool auxiliary = false;
    // Pixel estimate for the relative prefix weight (null: 1 everywhere).
    const Image* pixelEstimate = nullptr;
    // Index of the first sample: lets iterations continue one pixel's random sequence.
    uint64_t firstSampleIndex = 0;
    // Pass k of this render takes sample index firstSampleIndex + k * sampleStride +
    // sampleOffset: with N processes rendering one image, process r takes offset r and
    // stride N, so their random sequences never overlap and an spp budget renders the
    // same samples as one process would.
    uint64_t sampleStride = 1, sampleOffset = 0;
    // Learning renders: per-sample relative errors and costs for the image variance V and
    // cost C (null: not collected, nothing is paid for it).
    ImageStatistics* statistics = nullptr;
    // How V and the relative prefix weight measure a sample's error against its pixel.
    RelativeError relativeError = RelativeError::Relmse;
    // Learning renders with `--cost time`: every meter->stride()-th camera sample is timed
    // for the fixed cost per sample (render/sample_overhead.h; null: nothing is timed).
    SampleOverheadMeter* sampleOverhead = nullptr;
    // Record per-pixel RRS factors at depths 1..3 into the film's factor maps.
    bool recordFactors = false;
};

// The image a render would output if it were stopped now (--checkpoints): after the pass
// that crossed the checkpoint's time, what an interrupt there would write.
struct Checkpoint {
    double target = 0;   // the requested time
    double seconds = 0;  // when the image was taken, since the render started
    int spp = 0;         // complete passes in the image
    const Image& image;
};
using CheckpointCallback = std::function<void(const Checkpoint&)>;

// Requested checkpoint times (ascending) and what to do at each.
struct CheckpointRequest {
    std::vector<double> seconds;
    CheckpointCallback callback;

    bool active() const { return !seconds.empty() && callback; }
};

// Which requested times a render has passed: due(t) answers each time once.
class CheckpointSchedule {
public:
    explicit CheckpointSchedule(const CheckpointRequest& request) : request_(request) {}
    // The requested times passed by `seconds` and not answered before (ascending).
    std::vector<double> due(double seconds) {
        std::vector<double> out;
        while (next_ < request_.seconds.size() && request_.seconds[next_] <= seconds)
            out.push_back(request_.seconds[next_++]);
        return out;
    }

private:
    const CheckpointRequest& request_;
    size_t next_ = 0;
};

struct PassProgress {
    int passesDone = 0;
    int passesPlanned = 0;  // 0 when time-limited
    double seconds = 0;
    double budgetSeconds = 0;
};

using ProgressCallback = std::function<void(const PassProgress&)>;

struct RenderRun {
    RenderCounters counters;
    double seconds = 0;
    int passes = 0;            // complete passes
    bool interrupted = false;  // cancelled by the user
    double costSum = 0;        // sum of per-sample costs (rays)
};

// The tile edge for a width x height image on `workers` threads: `largest` (at least 4),
// halved while the image would have fewer than 4 tiles per worker, down to 8 pixels. A
// worker takes one tile at a time, so with fewer tiles than workers some would idle every
// pass (a 128 x 128 image has 16 tiles of 32 pixels); a few tiles per worker also let the
// longest-first queue even out the end of a pass. Smaller tiles cost more bookkeeping and
// locality, so large images keep the largest edge.
int tileEdgeFor(int width, int height, int largest, int workers);

// Renders passes into `film` until the budget is spent. A pass interrupted by the time
// limit or cancellation leaves some pixels with one sample more: each pixel's mean stays
// an unbiased estimate (the film keeps per-pixel counts).
RenderRun renderPasses(const Scene& scene, const Integrator& integrator, Film& film,
                       const RenderBudget& budget, const PassOptions& options,
                       const std::atomic<bool>* cancel, const ProgressCallback& progress);

}  // namespace ears
