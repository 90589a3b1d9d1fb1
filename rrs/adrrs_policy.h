// Adjoint-driven RR and splitting (Vorba & Krivanek 2016), the authors' baseline: the
// expected contribution of the continuation relative to the pixel, r = mean_c(T_c E_c)
// with E the cached mean reflected radiance of the vertex's bin, is kept inside a weight
// window around 1 by roulette (below) or splitting (above).
#pragma once

#include "rrs/cached_learning_policy.h"
#include "rrs/weight_window.h"

namespace ears {

// r < lower -> r / lower (roulette), r > upper -> r / upper (splitting), else 1; then
// clamped (and capped at 1 without splitting). Non-finite r gives the neutral 1.
float adrrsFactor(double relativeContribution, const WeightWindow& window, bool allowSplitting,
                  const RrsClamp& clamp);

class AdrrsPolicy final : public CachedLearningPolicy {
public:
    // allowSplitting = true: "adrrs"; false: "adrr".
    AdrrsPolicy(const RrsParams& params, bool allowSplitting)
        : CachedLearningPolicy(params, allowSplitting, false) {}
    // One kind of a per-kind pair, on the pair's cache.
    AdrrsPolicy(const RrsParams& params, bool allowSplitting,
                std::shared_ptr<StatisticsCache> shared, bool rebuilds)
        : CachedLearningPolicy(params, allowSplitting, std::move(shared), rebuilds) {}

    std::string name() const override { return allowSplitting_ ? "adrrs" : "adrr"; }
    float factor(const VertexContext& ctx) const override;

private:
    WeightWindow window_;
};

}  // namespace ears
