// Per-thread counters of one render, summed at the end (no atomics on the per-ray path).
#pragma once

#include <cstdint>

namespace ears {

struct RenderCounters {
    uint64_t cameraSamples = 0;
    uint64_t cameraRays = 0;
    uint64_t shadowRays = 0;
    uint64_t continuationRays = 0;
    uint64_t scatteringVertices = 0;  // vertices at which a policy was consulted
    uint64_t splitVertices = 0;       // vertices that got more than one continuation
    uint64_t extraBranches = 0;       // sum of (n - 1) over split vertices: paths added
    uint64_t killedVertices = 0;      // vertices whose path roulette ended (n == 0)
    uint64_t depthCapHits = 0;        // paths stopped by the work bound, not by max_depth
    uint64_t nonFiniteSamples = 0;    // camera samples discarded for NaN/Inf (should stay 0)
    double primarySplitSum = 0;       // sum of q at depth-1 vertices
    uint64_t primaryVertices = 0;
    // Media (volpath) work counters.
    uint64_t realScatterEvents = 0;
    uint64_t nullCollisions = 0;
    uint64_t majorantSteps = 0;
    uint64_t workBoundHits = 0;

    uint64_t totalRays() const { return cameraRays + shadowRays + continuationRays; }
    RenderCounters& operator+=(const RenderCounters& o) {
        cameraSamples += o.cameraSamples;
        cameraRays += o.cameraRays;
        shadowRays += o.shadowRays;
        continuationRays += o.continuationRays;
        scatteringVertices += o.scatteringVertices;
        splitVertices += o.splitVertices;
        extraBranches += o.extraBranches;
        killedVertices += o.killedVertices;
        depthCapHits += o.depthCapHits;
        nonFiniteSamples += o.nonFiniteSamples;
        primarySplitSum += o.primarySplitSum;
        primaryVertices += o.primaryVertices;
        realScatterEvents += o.realScatterEvents;
        nullCollisions += o.nullCollisions;
        majorantSteps += o.majorantSteps;
        workBoundHits += o.workBoundHits;
        return *this;
    }
};

}  // namespace ears
