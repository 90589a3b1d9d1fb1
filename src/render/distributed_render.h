// What rendering one image on several processes (MPI ranks, core/process_group.h) adds to
// the render loops: each process's share of an spp budget, the pooled counters, and the
// per-process figures of the render report. With one process all of it is an identity.
#pragma once

#include <nlohmann/json.hpp>

#include "core/process_group.h"
#include "render/render_loop.h"

namespace ears {

// Passes of a budget of `passes` that process `rank` of `size` renders: the global passes
// rank, rank + size, ... (PassOptions::sampleStride/sampleOffset number their samples).
inline int passShare(int passes, int rank, int size) {
    return passes <= 0 ? 0 : (passes - rank + size - 1) / size;
}

// Sets the sample numbering of this process in `options` (stride size, offset rank).
inline void interleaveSamples(PassOptions& options, const ProcessGroup& group) {
    options.sampleStride = uint64_t(group.size());
    options.sampleOffset = uint64_t(group.rank());
}

// The plain render loop (renderPasses) on several processes that take checkpoints: the
// render runs in rounds that end at the checkpoint times of rank 0's clock (each process
// finishes the pass in flight), and at the end of each round the processes exchange
// whether any was interrupted and pool their films for the checkpoint image, which the
// callback receives on every process. Without checkpoints renderPasses alone serves, and
// the processes exchange nothing until the end. Returns this process's own run; the film
// holds this process's own samples (sum it over the group afterwards).
RenderRun renderPassRounds(const Scene& scene, const Integrator& integrator, Film& film,
                           const RenderBudget& budget, PassOptions options,
                           const std::atomic<bool>* cancel, const ProgressCallback& progress,
                           const CheckpointRequest& checkpoints, const ProcessGroup& group);

// The render's counters summed over the processes (the most expensive sample and the wall
// time are the maxima, passes the sum: global passes), the same on every process.
RenderRun pooledRun(const RenderRun& local, const ProcessGroup& group);

// The "processes" object of the report: ranks, threads per rank and per rank its rays,
// seconds, passes and rays/s, and the communication so far. Collective.
nlohmann::json processStatistics(const RenderRun& local, int threads, const ProcessGroup& group);

}  // namespace ears
