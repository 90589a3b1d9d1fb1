// exp() for weights, where a relative error of a few 1e-6 does not matter but the call
// does: std::exp was a quarter of the denoiser's time. Branch-free, so loops over it can
// be vectorised.
#pragma once

#include <bit>
#include <cstdint>

namespace ears {

// e^x for x in [-86.5, 88] with a relative error below 1e-5 (tests/core/fast_exp_test.cpp;
// for large |x| the rounding of x log2 e dominates: half an ulp of it, times ln 2). Arguments
// outside are clamped to about that range (x log2 e to [-125, 127]), so the result is
// always finite and normal. x must not be NaN.
// e^x = 2^(x log2 e) = 2^k 2^f with k = floor(x log2 e) and f in [0, 1): 2^f is a degree-5
// polynomial (least-squares fit of the relative error on [0, 1), 1.6e-7 in exact
// arithmetic), and 2^k is written into the exponent bits.
inline float fastExp(float x) {
    constexpr float kLog2e = 1.44269504088896341f;
    float t = x * kLog2e;
    t = t < -125.0f ? -125.0f : (t > 127.0f ? 127.0f : t);
    const int truncated = int(t);
    const int k = truncated - (float(truncated) > t ? 1 : 0);  // floor for negative t too
    const float f = t - float(k);
    float p = 1.8753671e-3f;
    p = p * f + 8.9873484e-3f;
    p = p * f + 5.5835818e-2f;
    p = p * f + 2.4014658e-1f;
    p = p * f + 6.9315472e-1f;
    p = p * f + 9.9999984e-1f;
    return p * std::bit_cast<float>(uint32_t(k + 127) << 23);
}

}  // namespace ears
