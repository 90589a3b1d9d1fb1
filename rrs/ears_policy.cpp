#include "rrs/ears_policy.h"

#include <cmath>

namespace ears {

CacheParams cacheParamsFrom(const RrsParams& params) {
    CacheParams c;
    c.bounds = params.sceneBounds;
    c.usableThreshold = params.usableThreshold;
    c.splitThreshold = params.splitThreshold;
    c.memoryCapBytes = params.memoryCapBytes;
    return c;
}

EarsPolicy::EarsPolicy(const RrsParams& params, bool allowSplitting)
    : params_(params),
      allowSplitting_(allowSplitting),
      clamp_{params.splittingMin, params.splittingMax},
      classic_(params.rrDepth, params.classicMaxSurvival),
      cache_(cacheParamsFrom(params)),
      pretraining_(params.pretrainIterations > 0) {}

float EarsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.earsStartDepth || !ctx.smooth) return 1.0f;
    const size_t slot = cache_.slotOf(ctx.kind, ctx.position, ctx.direction);
    ctx.cacheSlot = int64_t(slot);
    const BinEstimate& e = cache_.estimateAt(slot);
    // No sample has reached this region yet: nothing to decide from.
    if (!e.valid) return 1.0f;
    return earsFactor(ctx.relativeWeight, e.factorR, e.factorS, imageFactor_, allowSplitting_,
                      clamp_);
}

void EarsPolicy::record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                        int n) {
    // Delta vertices never get a factor, so their statistics would never be read.
    if (!ctx.smooth) return;
    if (ctx.cacheSlot >= 0) cache_.splatAt(size_t(ctx.cacheSlot), lrSum, lrSumSq, cost, n);
    else cache_.splat(ctx.kind, ctx.position, ctx.direction, lrSum, lrSumSq, cost, n);
}

void EarsPolicy::beginIteration(int iteration) {
    pretraining_ = iteration < params_.pretrainIterations;
}

void EarsPolicy::endIteration(double imageFactor) {
    cache_.rebuild();
    // A degenerate image estimate (no samples, V = 0) keeps the previous factor.
    if (std::isfinite(imageFactor) && imageFactor > 0) imageFactor_ = imageFactor;
}

}  // namespace ears
