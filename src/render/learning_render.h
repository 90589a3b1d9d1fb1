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

struct LearningBudget {
    int spp = 0;         // total samples per pixel over all iterations (0 = none)
    double seconds = 0;  // total time (0 = none); iteration lengths follow the schedule
    double firstIterationSeconds = 1.0;  // doubles after every 8 iterations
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

// Iteration sizes for an spp budget: 2^floor(i / 8) spp each (1,...,1, 2,..., 4,...), the
// last iteration stretched so the total is exact. With `processes` rendering together
// every size is that many times larger (each process renders 2^floor(i / 8) of them).
std::vector<int> learningSppSchedule(int totalSpp, int processes = 1);

LearningResult renderLearning(const Scene& scene, const Integrator& integrator, RrsPolicy& policy,
                              const LearningBudget& budget, const PassOptions& baseOptions,
                              double outlierRejection, const std::atomic<bool>* cancel,
                              const ProgressCallback& progress,
                              FactorControl factorControl = FactorControl::Guarded,
                              const CheckpointRequest& checkpoints = {},
                              const ProcessGroup& group = singleProcess());

}  // namespace ears
