// bfloat16: the upper half of an IEEE float (sign, the full 8-bit exponent, 7 stored
// mantissa bits). It keeps float's range at a relative precision of 2^-8, for tables that
// are read at random on the per-ray path, where halving or quartering their size keeps
// more of them in cache.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ears {

// Round to nearest, ties to even. Finite inputs saturate at the largest finite bfloat16
// instead of rounding up to infinity (a huge factor must stay a finite number); infinities
// and NaN are kept.
inline uint16_t toBfloat16(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    if (std::isnan(value)) return uint16_t((bits >> 16) | 0x40u);  // stays a (quiet) NaN
    if (std::isinf(value)) return uint16_t(bits >> 16);
    const uint32_t rounded = bits + 0x7FFFu + ((bits >> 16) & 1u);
    const uint16_t half = uint16_t(rounded >> 16);
    if ((half & 0x7F80u) == 0x7F80u) return uint16_t((bits >> 31) ? 0xFF7Fu : 0x7F7Fu);
    return half;
}

inline float fromBfloat16(uint16_t half) {
    const uint32_t bits = uint32_t(half) << 16;
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

}  // namespace ears
