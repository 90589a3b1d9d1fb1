#include "rrs/ears_policy.h"

#include <cmath>

namespace ears {

float EarsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.earsStartDepth || !ctx.smooth) return 1.0f;
    const BinDecision& d = lookupDecision(ctx);
    // No sample has reached this region yet: nothing to decide from.
    if (!d.valid) return 1.0f;
    return earsFactor(ctx.relativeWeight, d.rouletteFactor(), d.splittingFactor(), imageFactor_,
                      allowSplitting_, clamp_);
}

void EarsPolicy::endIteration(double imageFactor) {
    CachedLearningPolicy::endIteration(imageFactor);
    // A degenerate image estimate (no samples, V = 0) keeps the previous factor.
    if (std::isfinite(imageFactor) && imageFactor > 0) imageFactor_ = imageFactor;
}

}  // namespace ears
