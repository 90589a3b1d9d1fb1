// Turning a real RRS factor into an integer number of continuations.
#pragma once

#include <cmath>

namespace ears {

// floor(q + xi): E[n] = q for xi uniform in [0, 1), so dividing by q keeps estimates unbiased.
inline int stochasticRound(float q, float xi) {
    if (!(q > 0)) return 0;
    return static_cast<int>(std::floor(q + xi));
}

}  // namespace ears
