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

enum class RayKind { Camera, Shadow, Continuation };

// The cost model of the RRS decisions, in one place: what tracing one ray adds to the cost
// of the vertex subtree it belongs to. As in the EARS authors' implementation every ray
// costs the same (wall-clock time is too noisy to learn from). A model that also charges
// tracking work in media would extend this function and its callers' arguments.
inline double rayCost(RayKind) { return 1.0; }

// Counts a traced ray in the statistics and charges its cost.
inline void chargeRay(RayKind kind, double& cost, RenderCounters& counters) {
    cost += rayCost(kind);
    switch (kind) {
        case RayKind::Camera:
            counters.cameraRays++;
            break;
        case RayKind::Shadow:
            counters.shadowRays++;
            break;
        case RayKind::Continuation:
            counters.continuationRays++;
            break;
    }
}

}  // namespace ears
