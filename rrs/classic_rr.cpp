#include <cmath>

#include "rrs/policy.h"

namespace ears {

float ClassicRrPolicy::factor(const VertexContext& ctx) const {
    if (ctx.depth < startDepth_ || !ctx.smooth) return 1.0f;
    // Survival proportional to the expected contribution of the continuation relative to
    // the camera sample, as in the EARS authors' "classic" baseline.
    const float survival = (ctx.throughput * ctx.albedo).average();
    if (!std::isfinite(survival)) return 1.0f;
    return clampValue(survival, 0.0f, maxSurvival_);
}

}  // namespace ears
