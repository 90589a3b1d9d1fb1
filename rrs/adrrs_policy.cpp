#include "rrs/adrrs_policy.h"

#include <algorithm>
#include <cmath>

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

float AdrrsPolicy::factor(const VertexContext& ctx) const {
    if (pretraining_) return classic_.factor(ctx);
    if (ctx.depth < params_.adrrsStartDepth || !ctx.smooth) return 1.0f;
    const BinEstimate& e = lookup(ctx);
    if (!e.valid) return 1.0f;
    double r = 0;
    for (int c = 0; c < 3; ++c) {
        // Unlit channels contribute nothing, even under an infinite weight.
        if (e.mean[c] != 0) r += double(ctx.relativeWeight[c]) * double(e.mean[c]);
    }
    return adrrsFactor(r / 3.0, window_, allowSplitting_, clamp_);
}

}  // namespace ears
