// One Russian-roulette-and-splitting vertex, written once for surface and medium vertices
// of both integrators so that every RRS rule lives here: the policy's factor q (with the
// splitting budget), stochastic rounding into n = floor(q + xi) continuations, the per-kind
// counters, the continuations themselves (the integrator's callback), and the splat of
// the vertex's statistics into the policy.
#pragma once

#include "core/rgb.h"
#include "media/tracking.h"
#include "render/cost_model.h"
#include "render/integrator.h"
#include "render/render_stats.h"
#include "rrs/stochastic_rounding.h"
#include "rrs/vertex_context.h"

namespace ears {

// What an RRS vertex needs from the camera sample it belongs to.
struct RrsSampleScope {
    RrsSampleScope(Pcg32& r, RenderCounters& c) : rng(r), counters(c) {}

    Pcg32& rng;
    RenderCounters& counters;
    DepthFactorSums* factors = nullptr;  // non-null when false-colour maps are recorded
    double rays = 0;                     // rays traced so far (render_stats.h charges them)
    const TrackingWork* work = nullptr;  // the sample's tracking work, in media
    CostModel model;
    // The subtree costs of the deciding vertices met so far below the innermost deciding
    // vertex being traced (rrsVertex's own-cost bookkeeping).
    double childCost = 0;

    // The camera sample's cost so far (render/cost_model.h).
    double cost() const { return work ? model.cost(rays, *work) : rays; }
};

struct RrsVertexOutcome {
    Rgb sum;  // sum of the continuations' contributions, in the integrator's units
    float q = 1.0f;
    int n = 1;
};

// `decides`: the method is consulted (a smooth surface vertex or a medium vertex); other
// vertices continue once, uncounted. `maxCostPerSample`: no splitting once the camera
// sample's tree has cost this much (any rule that depends only on the past keeps the
// estimator unbiased). `continuation(q)` traces one continuation, whose prefix the
// integrator divides by q, and returns its contribution. `toVertexUnits(q)` turns a
// contribution into the vertex's reflected-radiance estimate before dividing by q (what the
// policy learns from): 1 for an integrator whose contributions are relative to the vertex,
// q / prefix throughput for one that carries pixel units.
template <class Policy, class Continuation, class ToVertexUnits>
inline RrsVertexOutcome rrsVertex(Policy& policy, const VertexContext& ctx, bool decides,
                                  bool learns, double maxCostPerSample, RrsSampleScope& scope,
                                  Continuation&& continuation, ToVertexUnits&& toVertexUnits) {
    RrsVertexOutcome out;
    if (decides) {
        out.q = policy.factor(ctx);
        if (out.q > 1.0f && scope.cost() > maxCostPerSample) out.q = 1.0f;
        out.n = out.q == 1.0f ? 1 : stochasticRound(out.q, scope.rng.nextFloat());
    }
    const double costBefore = scope.cost();
    const double outerChildCost = scope.childCost;
    if (decides) scope.childCost = 0;
    Rgb sumSq;
    for (int i = 0; i < out.n; ++i) {
        const Rgb c = continuation(out.q);
        out.sum += c;
        if (learns) sumSq += c * c;
    }
    if (!decides) return out;
    const double cost = scope.cost() - costBefore;
    // This vertex's own cost is its subtree's less that of the deciding vertices in it; to
    // the vertex above, the whole subtree is a child's.
    const double ownCost = cost - scope.childCost;
    scope.childCost = outerChildCost + cost;
    scope.counters.kinds[size_t(ctx.kind)].add(ctx.depth, out.q, out.n, cost, ownCost);
    if (scope.factors) scope.factors->add(ctx.kind, ctx.depth, out.q);
    if (learns) {
        const Rgb s = toVertexUnits(out.q);
        policy.record(ctx, out.sum * s, sumSq * s * s, cost, out.n);
    }
    return out;
}

}  // namespace ears
