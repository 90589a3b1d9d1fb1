// Scalar helpers and constants shared by every room of the renderer.
#pragma once

// Forces inlining of the small functions of the innermost loops (a grid lookup, one majorant
// step) where GCC's size heuristics would otherwise emit a call per tentative collision.
#define EARS_ALWAYS_INLINE inline __attribute__((always_inline))

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ears {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kTwoPi = 2.0f * kPi;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kInvTwoPi = 1.0f / kTwoPi;
inline constexpr float kInvFourPi = 1.0f / (4.0f * kPi);
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Largest float strictly below one: keeps sample values in [0, 1).
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

template <typename T>
constexpr T clampValue(T v, T lo, T hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}

template <typename T>
constexpr T sqr(T v) {
    return v * v;
}

inline float safeSqrt(float v) { return std::sqrt(std::max(v, 0.0f)); }
inline float safeAcos(float v) { return std::acos(clampValue(v, -1.0f, 1.0f)); }
inline float safeAsin(float v) { return std::asin(clampValue(v, -1.0f, 1.0f)); }
inline float lerp(float t, float a, float b) { return (1.0f - t) * a + t * b; }
inline float degToRad(float deg) { return deg * (kPi / 180.0f); }
inline float radToDeg(float rad) { return rad * (180.0f / kPi); }

// Power heuristic with beta = 2 (Veach), written to be safe for infinite pdfs.
inline float powerHeuristic(float pdfA, float pdfB) {
    if (std::isinf(pdfA)) return 1.0f;
    const float a = pdfA * pdfA;
    const float b = pdfB * pdfB;
    return a + b > 0.0f ? a / (a + b) : 0.0f;
}

}  // namespace ears
