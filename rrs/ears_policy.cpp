#include "rrs/ears_policy.h"

#include <cmath>

namespace ears {

void EarsPolicy::endIteration(double imageFactor) {
    CachedLearningPolicy::endIteration(imageFactor);
    // A degenerate image estimate (no samples, V = 0) keeps the previous factor.
    if (std::isfinite(imageFactor) && imageFactor > 0)
        imageFactor_ = imageFactor * params_.imageFactorScale;
}

}  // namespace ears
