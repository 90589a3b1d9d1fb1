#include "rrs/adrrs_policy.h"

#include <algorithm>
#include <cmath>

#include "rrs/ears_policy.h"

namespace ears {

float adrrsFactor(double r, const WeightWindow& window, bool allowSplitting,
                  const RrsClamp& clamp) {
    const double hi = allowSplitting ? clamp.maxFactor : std::min(clamp.maxFactor, 1.0f);
    const double lo = std::min<double>(clamp.minFactor, hi);
    double q = 1.0;
    if (std::isnan(r) || r < 0) {
        q = 1.0;
    } else if (r < window.lower) {
        q = r / window.lower;
    } else if (r > window.upper) {
        q = r / window.upper;  // inf stays inf and is clamped below
    }
    return static_cast<float>(std::clamp(q, lo, hi));
}

AdrrsPolicy::AdrrsPolicy(const RrsParams& params, bool allowSplitting)
    : params_(params),
      allowSplitting_(allowSplitting),
      clamp_{params.splittingMin, params.splittingMax},
      classic_(params.rrDepth, params.classicMaxSurvival),
      cache_(cacheParamsFrom(params)),
      pretraining_(params.pretrainIterations > 0) {}

float AdrrsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.adrrsStartDepth || !ctx.smooth) return 1.0f;
    const size_t slot = cache_.slotOf(ctx.kind, ctx.position, ctx.direction);
    ctx.cacheSlot = int64_t(slot);
    const BinEstimate& e = cache_.estimateAt(slot);
    if (!e.valid) return 1.0f;
    double r = 0;
    for (int c = 0; c < 3; ++c) {
        // Unlit channels contribute nothing, even under an infinite weight.
        if (e.mean[c] != 0) r += double(ctx.relativeWeight[c]) * double(e.mean[c]);
    }
    return adrrsFactor(r / 3.0, window_, allowSplitting_, clamp_);
}

void AdrrsPolicy::record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq,
                         double cost, int n) {
    if (!ctx.smooth) return;
    if (ctx.cacheSlot >= 0) cache_.splatAt(size_t(ctx.cacheSlot), lrSum, lrSumSq, cost, n);
    else cache_.splat(ctx.kind, ctx.position, ctx.direction, lrSum, lrSumSq, cost, n);
}

void AdrrsPolicy::beginIteration(int iteration) {
    pretraining_ = iteration < params_.pretrainIterations;
}

void AdrrsPolicy::endIteration(double) { cache_.rebuild(); }

}  // namespace ears
