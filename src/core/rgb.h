// Linear-sRGB radiometric quantities (radiance, reflectance, throughput).
#pragma once

#include <cmath>

#include "core/math.h"

namespace ears {

struct Rgb {
    float r = 0, g = 0, b = 0;
    constexpr Rgb() = default;
    constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit Rgb(float v) : r(v), g(v), b(v) {}

    constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr Rgb operator-(const Rgb& o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr Rgb operator*(const Rgb& o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr Rgb operator/(const Rgb& o) const { return {r / o.r, g / o.g, b / o.b}; }
    constexpr Rgb operator*(float s) const { return {r * s, g * s, b * s}; }
    constexpr Rgb operator/(float s) const { return {r / s, g / s, b / s}; }
    constexpr Rgb& operator+=(const Rgb& o) {
        r += o.r;
        g += o.g;
        b += o.b;
        return *this;
    }
    constexpr Rgb& operator*=(const Rgb& o) {
        r *= o.r;
        g *= o.g;
        b *= o.b;
        return *this;
    }
    constexpr Rgb& operator*=(float s) {
        r *= s;
        g *= s;
        b *= s;
        return *this;
    }
    constexpr Rgb& operator/=(float s) {
        r /= s;
        g /= s;
        b /= s;
        return *this;
    }
    constexpr bool operator==(const Rgb& o) const = default;

    constexpr bool isBlack() const { return r == 0 && g == 0 && b == 0; }
    constexpr float average() const { return (r + g + b) * (1.0f / 3.0f); }
    constexpr float maxValue() const { return r > g ? (r > b ? r : b) : (g > b ? g : b); }
    constexpr float minValue() const { return r < g ? (r < b ? r : b) : (g < b ? g : b); }
    // Rec. 709 / linear sRGB luminance.
    constexpr float luminance() const { return 0.212671f * r + 0.715160f * g + 0.072169f * b; }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};

constexpr Rgb operator*(float s, const Rgb& c) { return c * s; }
inline Rgb expRgb(const Rgb& c) { return {std::exp(c.r), std::exp(c.g), std::exp(c.b)}; }
inline Rgb sqrtRgb(const Rgb& c) { return {std::sqrt(c.r), std::sqrt(c.g), std::sqrt(c.b)}; }
// Component-wise division that maps x/0 to 0 (for ratios of pdfs and weights).
inline Rgb safeDivide(const Rgb& a, const Rgb& b) {
    return {b.r != 0 ? a.r / b.r : 0.0f, b.g != 0 ? a.g / b.g : 0.0f, b.b != 0 ? a.b / b.b : 0.0f};
}

}  // namespace ears
