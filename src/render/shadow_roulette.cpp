#include "render/shadow_roulette.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ears {

float shadowWalkThreshold(const ShadowRoulette& rule, float relativeUnoccluded, float fractionSoFar,
                          float walkStart) {
    if (!(rule.edge > 0)) return kShadowRouletteThreshold;
    const float expected = relativeUnoccluded * fractionSoFar;
    if (!(expected > 0) || !std::isfinite(expected)) return kShadowRouletteThreshold;
    return std::min(walkStart * rule.edge / expected, std::numeric_limits<float>::max());
}

float lightSampleSurvivalWeight(const ShadowRoulette& rule, float relativeUnoccluded, Pcg32& rng) {
    if (!(rule.edge > 0)) return 1.0f;
    const float threshold = shadowWalkThreshold(rule, relativeUnoccluded, 1.0f, 1.0f);
    if (!(threshold > 1)) return 1.0f;
    return rng.nextFloat() * threshold < 1 ? threshold : 0.0f;
}

}  // namespace ears
