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
    // From earsStartDepth, at smooth vertices. Where the bin holds too few samples to
    // decide from, classic RR's factor, as in pre-training.
    // Inline (below) so that integrators specialised on this class inline it.
    float factor(const VertexContext& ctx) const override;
    // Rebuilds the cache and takes the image factor sqrt(C / V) of the finished iteration,
    // times RrsParams::imageFactorScale.
    void endIteration(double imageFactor) override;
    // The factor the decisions use (scaled).
    double imageFactor() const { return imageFactor_; }

private:
    // Classic RR's factor for a vertex whose bin is too thin to decide from. After
    // pre-training the integrators leave a surface vertex's albedo out (evaluating it costs
    // speed: docs/performance.md, "Classic RR at thin bins"), so there the survival is the prefix
    // throughput alone (the mean over the channels, before this bounce's weight, with no
    // index-of-refraction term, so inside glass it is lower than pbrt's rule): it still
    // ends a path, since every earlier bounce's weight carries its BSDF's albedo. Medium
    // vertices always know theirs.
    float thinBinFactor(const VertexContext& ctx) const;

    double imageFactor_ = 1.0;
};

inline float EarsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.earsStartDepth || !ctx.smooth) return 1.0f;
    const BinDecision& d = lookupDecision(ctx);
    // No sample, or too few to trust (RrsParams::minDecisionSamples), has reached this
    // region yet: nothing to decide from, so the region keeps pre-training's classic RR.
    // Factor 1 there would bound nothing: in a bright, high-albedo medium the unlearned
    // paths of a small image ran far longer than under classic RR.
    if (!d.valid) return thinBinFactor(ctx);
    return earsFactor(ctx.relativeWeight, d.rouletteFactor(), d.splittingFactor(), imageFactor_,
                      allowSplitting_, clamp_, params_.splitRounding);
}

inline float EarsPolicy::thinBinFactor(const VertexContext& ctx) const {
    if (ctx.kind == VertexKind::Medium) return classic_.factor(ctx);
    VertexContext unknownAlbedo = ctx;
    unknownAlbedo.albedo = Rgb(1.0f);
    return classic_.factor(unknownAlbedo);
}

}  // namespace ears
