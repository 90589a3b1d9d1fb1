// Russian roulette and splitting (RRS) policies. The integrator asks `factor` at every
// scattering vertex and continues the path floor(q + xi) times, dividing each
// continuation's contribution by q. Learning policies also receive, per vertex, the sum
// and sum of squares of the continuations' reflected-radiance estimates and the cost of
// the vertex's subtree (`record`), and rebuild their decision data between iterations.
//
// Call sequence a render loop must follow (rrs/policy_factory.h builds the policy):
//
//   policy = createRrsPolicy(name, params);          // params.sceneBounds = scene bounds
//   ImageStatistics stats(params.outlierRejection);  // only if policy->learns()
//   IterationMerger merger(policy->learns());        // weight by 1/V only when learning
//   pixelEstimate = constant 0.5                     // only if policy->needsPixelEstimate()
//   for iteration i = 0, 1, ...:
//       policy->beginIteration(i);                   // single-threaded; selects pre-training
//       stats.beginIteration();
//       for each 1-spp pass of the iteration:
//           parallel over tiles, one ImageStatistics::Accumulator per tile/thread:
//               per camera sample: ctx.relativeWeight = throughput * relativeErrorScale(I~);
//                   at every scattering vertex: q = policy->factor(ctx) (const, thread-safe);
//                   n = stochasticRound(q, xi); trace n atomic continuations (NEE + BSDF),
//                   each continuation's prefix divided by q; if policy->learns():
//                   policy->record(ctx, sum Lr, sum Lr^2, subtree cost, n) (thread-safe);
//               acc.add(sample value L, pixelEstimate, camera-sample cost)
//               stats.merge(acc)                     // once per tile, takes a mutex
//           stats.endPass();                         // drops the K largest errors of the pass
//       estimate = stats.endIteration();             // V, C, imageFactor = sqrt(C / V)
//       merger.add(iteration mean image, spp of the iteration, estimate.variance);
//       policy->endIteration(estimate.imageFactor);  // rebuild the cache; off the ray path
//       pixelEstimate = denoise(merger.merged(), albedo, normal, variance)
//
// factor() and record() may be called concurrently from any number of threads between
// beginIteration() and endIteration(); the hooks themselves must not overlap a pass.
// Policies that do not learn (none, classic) ignore the hooks, so a loop may skip them.
#pragma once

#include <memory>
#include <string>

#include "core/rgb.h"
#include "rrs/vertex_context.h"

namespace ears {

class StatisticsCache;
class ProcessGroup;

class RrsPolicy {
public:
    virtual ~RrsPolicy() = default;

    virtual std::string name() const = 0;

    // The real-valued RRS factor q >= 0 at this vertex (1 = plain continuation).
    virtual float factor(const VertexContext& ctx) const = 0;

    // True if record() stores anything: the integrator skips computing second moments
    // and costs per vertex when it is false.
    virtual bool learns() const { return false; }
    // True if the policy reads VertexContext::albedo: the integrator evaluates it (a BSDF
    // texture lookup per vertex) only then. A learning policy's answer changes between
    // iterations, so integrators ask per vertex; hence a plain flag rather than a virtual
    // call, which a policy sets in its constructor and in beginIteration().
    bool usesAlbedo() const { return usesAlbedo_; }
    // True if the policy reads VertexContext::relativeWeight (needs a pixel estimate).
    virtual bool needsPixelEstimate() const { return false; }
    // How shadow rays from a vertex of `kind` roulette their running transmittance
    // estimate in media (render/volume_lighting.h, ShadowRoulette). 0: on the estimate
    // itself, below a fixed threshold. > 0: relative to the pixel; the light sample's
    // expected contribution, as a fraction of the pixel estimate, is held at or above this
    // edge by roulette below it. Only a policy with a pixel estimate can say > 0.
    virtual float shadowRouletteEdge(VertexKind kind) const {
        (void)kind;
        return 0.0f;
    }

    // One splat per vertex: `lrSum`/`lrSumSq` are the sums over the n continuations of the
    // vertex's reflected-radiance estimate and its square (per channel, before dividing
    // by q); `cost` is the cost of the vertex's whole subtree.
    virtual void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                        int n) {
        (void)ctx, (void)lrSum, (void)lrSumSq, (void)cost, (void)n;
    }

    // Called by the integrator as soon as it knows where the next scattering vertex is, so
    // that the decision data can be loading while the vertex is shaded: returns the value
    // for VertexContext::cacheSlot (-1 for policies without a cache).
    // `directionResolution` as VertexContext::directionResolution.
    virtual int64_t prepareVertex(VertexKind kind, const Vec3& position, const Vec3& direction,
                                  int directionResolution) const {
        (void)kind, (void)position, (void)direction, (void)directionResolution;
        return -1;
    }

    // Called before the first pass of iteration `iteration` (0-based). Learning policies
    // use classic RR during the first RrsParams::pretrainIterations iterations.
    virtual void beginIteration(int iteration) { (void)iteration; }
    // Called after the last pass of an iteration with the image factor sqrt(C / V) of that
    // iteration (ImageStatistics). Learning policies rebuild their decision data here.
    virtual void endIteration(double imageFactor) { (void)imageFactor; }
    // True while the policy delegates to classic RR (the pre-training iterations).
    virtual bool pretraining() const { return false; }
    // The learning policies' cache, for per-render statistics (nodes, memory); nullptr for
    // policies without one.
    virtual const StatisticsCache* statisticsCache() const { return nullptr; }
    // Renders on several processes: learning policies pool their statistics over `group`
    // at every endIteration() (StatisticsCache::shareWith), so all take the same decisions.
    // Collective, before the first pass: it may rebuild the cache's initial tree for the
    // processes' largest thread count, and throws InputError if the memory cap cannot
    // hold it.
    virtual void shareStatistics(const ProcessGroup* group) { (void)group; }

protected:
    bool usesAlbedo_ = false;
};

// No roulette, no splitting: q = 1 everywhere.
class NoRrsPolicy final : public RrsPolicy {
public:
    std::string name() const override { return "none"; }
    float factor(const VertexContext&) const override { return 1.0f; }
};

// Throughput x albedo roulette from a start depth, survival capped at maxSurvival.
class ClassicRrPolicy final : public RrsPolicy {
public:
    explicit ClassicRrPolicy(int startDepth = 5, float maxSurvival = 0.95f)
        : startDepth_(startDepth), maxSurvival_(maxSurvival) {
        usesAlbedo_ = true;
    }
    std::string name() const override { return "classic"; }
    float factor(const VertexContext& ctx) const override;

private:
    int startDepth_;
    float maxSurvival_;
};

}  // namespace ears
