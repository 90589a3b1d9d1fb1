// EARS (Rath et al. 2022): efficiency-aware Russian roulette and splitting. The factor at a
// vertex is one fixed-point step (rrs/fixed_point.h) from the relative prefix weight, the
// cached local variance/second moment over cost of the vertex's bin, and the image factor
// sqrt(C / V) of the last finished iteration.
#pragma once

#include "rrs/cached_learning_policy.h"

namespace ears {

class EarsPolicy final : public CachedLearningPolicy {
public:
    // allowSplitting = true: "ears-rrs"; false: "ears-rr" (factors capped at 1).
    EarsPolicy(const RrsParams& params, bool allowSplitting)
        : CachedLearningPolicy(params, allowSplitting, true) {}
    // One kind of a per-kind pair, on the pair's cache (which must keep EARS decisions).
    EarsPolicy(const RrsParams& params, bool allowSplitting,
               std::shared_ptr<StatisticsCache> shared, bool rebuilds)
        : CachedLearningPolicy(params, allowSplitting, std::move(shared), rebuilds) {}

    std::string name() const override { return allowSplitting_ ? "ears-rrs" : "ears-rr"; }
    // From earsStartDepth, at smooth vertices; 1 where the bin holds no samples yet.
    // Inline (below) so that integrators specialised on this class inline it.
    float factor(const VertexContext& ctx) const override;
    // Rebuilds the cache and takes the image factor sqrt(C / V) of the finished iteration,
    // times RrsParams::imageFactorScale.
    void endIteration(double imageFactor) override;
    // The factor the decisions use (scaled).
    double imageFactor() const { return imageFactor_; }

private:
    double imageFactor_ = 1.0;
};

inline float EarsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.earsStartDepth || !ctx.smooth) return 1.0f;
    const BinDecision& d = lookupDecision(ctx);
    // No sample, or too few to trust (RrsParams::minDecisionSamples), has reached this
    // region yet: nothing to decide from.
    if (!d.valid) return 1.0f;
    return earsFactor(ctx.relativeWeight, d.rouletteFactor(), d.splittingFactor(), imageFactor_,
                      allowSplitting_, clamp_, params_.splitRounding);
}

}  // namespace ears
