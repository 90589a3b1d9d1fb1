// Per-thread counters of one render, summed at the end (no atomics on the per-ray path).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace ears {

// What the RRS methods did at the vertices of one kind (surface or medium).
struct VertexKindCounters {
    static constexpr int kDepths = 4;  // per-depth figures for depths 1..kDepths
    uint64_t vertices = 0;             // vertices at which a policy was consulted
    double factorSum = 0;              // sum of their factors q
    uint64_t split = 0;                // vertices that got more than one continuation
    uint64_t extraBranches = 0;        // sum of (n - 1) over split vertices: paths added
    uint64_t killed = 0;               // vertices whose path roulette ended (n == 0)
    double costSum = 0;                // sum of the vertices' subtree costs
    // Sum of the vertices' own costs: their subtree costs less those of the deciding
    // vertices below them, i.e. the cost of their continuations up to the next deciding
    // vertex (light samples, the ray to it, delta bounces and null-boundary crossings on
    // the way). Over both kinds, all a camera sample cost after it reached its first
    // deciding vertex: everything but the camera ray and whatever it traced before that
    // vertex, or all of it for a sample that met none (render/rrs_vertex.h).
    double ownCostSum = 0;
    // Light samples from vertices of this kind that the pixel-relative roulette dropped
    // before their shadow rays were traced (render/shadow_roulette.h).
    uint64_t lightSamplesRouletted = 0;
    std::array<uint64_t, kDepths> depthVertices{};
    std::array<double, kDepths> depthFactorSum{};

    void add(int depth, float q, int n, double cost, double ownCost) {
        ++vertices;
        factorSum += q;
        if (n == 0) ++killed;
        if (n > 1) {
            ++split;
            extraBranches += uint64_t(n - 1);
        }
        costSum += cost;
        ownCostSum += ownCost;
        if (depth >= 1 && depth <= kDepths) {
            ++depthVertices[size_t(depth - 1)];
            depthFactorSum[size_t(depth - 1)] += q;
        }
    }
    VertexKindCounters& operator+=(const VertexKindCounters& o) {
        vertices += o.vertices;
        factorSum += o.factorSum;
        split += o.split;
        extraBranches += o.extraBranches;
        killed += o.killed;
        costSum += o.costSum;
        ownCostSum += o.ownCostSum;
        lightSamplesRouletted += o.lightSamplesRouletted;
        for (int d = 0; d < kDepths; ++d) {
            depthVertices[size_t(d)] += o.depthVertices[size_t(d)];
            depthFactorSum[size_t(d)] += o.depthFactorSum[size_t(d)];
        }
        return *this;
    }
};

struct RenderCounters {
    uint64_t cameraSamples = 0;
    uint64_t cameraRays = 0;
    uint64_t shadowRays = 0;
    uint64_t continuationRays = 0;
    // Per vertex kind, indexed by VertexKind (0 surface, 1 medium).
    std::array<VertexKindCounters, 2> kinds{};
    uint64_t depthCapHits = 0;      // paths stopped by the work bound, not by max_depth
    uint64_t nonFiniteSamples = 0;  // camera samples discarded for NaN/Inf (should stay 0)
    // Media (volpath) work counters.
    uint64_t realScatterEvents = 0;
    uint64_t nullCollisions = 0;
    uint64_t majorantSteps = 0;
    // Density lookups of shadow rays (part of the tentative collisions that null and real
    // collisions count): which share of the tracking work light sampling takes.
    uint64_t shadowLookups = 0;
    uint64_t workBoundHits = 0;
    // Scene queries a walk made unnecessary: it ended in a collision inside a medium box
    // that no surface enters (Scene::surfaceFreeEnd), or reached the face of a box that is
    // the medium's whole boundary and crossed it there (Scene::boundaryBox); shadow walks
    // included.
    uint64_t sceneQueriesSkipped = 0;
    // The most expensive camera sample (its whole splitting tree, in the cost model's
    // units): what the splitting budget and the work bounds keep finite.
    double maxSampleCost = 0;

    uint64_t totalRays() const { return cameraRays + shadowRays + continuationRays; }
    // Both kinds together.
    uint64_t scatteringVertices() const { return kinds[0].vertices + kinds[1].vertices; }
    uint64_t splitVertices() const { return kinds[0].split + kinds[1].split; }
    uint64_t extraBranches() const { return kinds[0].extraBranches + kinds[1].extraBranches; }
    uint64_t killedVertices() const { return kinds[0].killed + kinds[1].killed; }
    uint64_t primaryVertices() const {
        return kinds[0].depthVertices[0] + kinds[1].depthVertices[0];
    }
    double primarySplitSum() const {
        return kinds[0].depthFactorSum[0] + kinds[1].depthFactorSum[0];
    }

    RenderCounters& operator+=(const RenderCounters& o) {
        cameraSamples += o.cameraSamples;
        cameraRays += o.cameraRays;
        shadowRays += o.shadowRays;
        continuationRays += o.continuationRays;
        for (size_t k = 0; k < kinds.size(); ++k) kinds[k] += o.kinds[k];
        depthCapHits += o.depthCapHits;
        nonFiniteSamples += o.nonFiniteSamples;
        realScatterEvents += o.realScatterEvents;
        nullCollisions += o.nullCollisions;
        majorantSteps += o.majorantSteps;
        shadowLookups += o.shadowLookups;
        workBoundHits += o.workBoundHits;
        sceneQueriesSkipped += o.sceneQueriesSkipped;
        maxSampleCost = std::max(maxSampleCost, o.maxSampleCost);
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
