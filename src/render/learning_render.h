// The learning render loop of EARS and ADRRS (Rath et al. 2022, Sec. 5; the authors'
// schedule in ../shared/notes/ears-reference.md): iterations of 1-spp passes with growing
// lengths, classic RR during pre-training, the cache and image statistics rebuilt after
// every iteration, the final image merged by inverse variance, and a denoised merged image
// as the pixel estimate of the next iteration. Policies that do not learn never come here.
//
// On several processes (`group`), every process renders its share of each iteration's
// passes; after the iteration the films, the image statistics and the cache's splats are
// summed over all of them, so each holds the same merged image, the same V and C and the
// same cache, and takes the same decisions. Rank 0 alone decides the schedule (iteration
// lengths of a time budget, when to stop, when to denoise) and broadcasts it, so no process
// follows its own clock; a cancel on any process stops all after the iteration. The
// result's `run` holds this process's own counters. Checkpoints are not taken.
#pragma once

#include <atomic>
#include <vector>

#include "core/image.h"
#include "core/process_group.h"
#include "render/film.h"
#include "render/render_loop.h"
#include "rrs/image_factor_control.h"

namespace ears {

class Scene;
class RrsPolicy;

struct IterationRecord {
    int index = 0;
    int spp = 0;
    double seconds = 0;
    double cost =
        0;  // C: mean cost per camera sample (after outlier rejection), fixed part included
    double sampleOverhead = 0;         // the fixed part of C (`--cost time`; else 0)
    double variance = 0;               // V: mean squared relative error per camera sample
    double efficiency = 0;             // 1 / (C V)
    double imageFactor = 1;            // sqrt(C / V) of this iteration: the paper's next factor
    double varianceRelativeError = 0;  // of V, from its samples
    double factorUsed = 1;             // the image factor this iteration decided with
    double nextFactor = 1;             // what the next iteration uses (rrs/image_factor_control.h)
    bool factorRejected = false;       // measurably less efficient than the best: reverted
    double mergeWeight = 0;            // final weight of the iteration in the merged image
    bool pretraining = false;
    size_t rejected = 0;  // outlier samples dropped
    // Renders on several processes: the hash of the statistics cache after this iteration's
    // rebuild (StatisticsCache::contentHash; equal on every process), and what this
    // iteration exchanged (bytes this process sent, seconds in collectives).
    uint64_t cacheHash = 0;
    uint64_t communicationBytes = 0;
    double communicationSeconds = 0;
};

// Fewest camera samples an iteration of an spp budget holds (a small budget lowers it, below):
// about one 1-spp pass of a 1-Mpx image, the smallest iteration of the authors' renders.
// An iteration's V and C steer the next one's image factor, and V is a mean of squared
// relative errors, heavy-tailed wherever rare bright paths exist: from a 1-spp pass of a
// small image (16,384 samples at 128x128) it scatters by orders of magnitude between
// identical iterations, and a low draw locks EARS into strong roulette (docs/rrs.md).
constexpr long long kMinIterationSamples = 1LL << 20;
// ... but a base iteration is at most this fraction of an spp budget (see
// learningSppSchedule).
constexpr long long kBaseIterationsPerBudget = 64;

struct LearningBudget {
    int spp = 0;         // total samples per pixel over all iterations (0 = none)
    double seconds = 0;  // total time (0 = none); iteration lengths follow the schedule
    double firstIterationSeconds = 1.0;  // doubles after every 8 iterations
    // With an spp budget: the fewest camera samples of an iteration (learningSppSchedule).
    long long minIterationSamples = kMinIterationSamples;
};

struct LearningResult {
    Image merged;  // the final image
    // Auxiliary features, rendered during pre-training: until they have 16 spp, or in every
    // pre-training iteration when PassOptions::auxiliary asks for the layers.
    Image albedo, normal;
    std::unique_ptr<Film> factorFilm;  // RRS factor maps of the last iteration
    std::vector<IterationRecord> iterations;
    RenderRun run;  // summed over iterations
    int totalSpp = 0;
};

// Iteration sizes for an spp budget on an image of `pixels` pixels: base * 2^floor(i / 8)
// spp each, the last iteration stretched so the total is exact. base is the fewest spp that
// give `minSamples` camera samples (with the default, 1 from 1 Mpx up; minSamples = 1 is
// the authors' 1-spp start at any size), but at most totalSpp / kBaseIterationsPerBudget
// (at least 1). With `processes` rendering together, base is rounded up to a multiple of
// the process count (each process renders base / processes of every iteration's passes).
std::vector<int> learningSppSchedule(int totalSpp, long long pixels, int processes = 1,
                                     long long minSamples = kMinIterationSamples);

LearningResult renderLearning(const Scene& scene, const Integrator& integrator, RrsPolicy& policy,
                              const LearningBudget& budget, const PassOptions& baseOptions,
                              double outlierRejection, const std::atomic<bool>* cancel,
                              const ProgressCallback& progress,
                              FactorControl factorControl = FactorControl::Guarded,
                              const CheckpointRequest& checkpoints = {},
                              const ProcessGroup& group = singleProcess());

}  // namespace ears
