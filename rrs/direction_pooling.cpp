#include "rrs/direction_pooling.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ears {

double poolingScoreChange(std::span<const float> directional, float pooled,
                          std::span<const BinSecondMoment> iteration) {
    if (!std::isfinite(pooled)) return 0;
    const double p = pooled;
    double change = 0;
    for (size_t b = 0; b < std::min(directional.size(), iteration.size()); ++b) {
        const double d = directional[b], n = iteration[b].count;
        if (!std::isfinite(d) || !(n > 0)) continue;
        change += n * (p * p - d * d) - 2.0 * (p - d) * iteration[b].sumSq;
    }
    return change;
}

}  // namespace ears
