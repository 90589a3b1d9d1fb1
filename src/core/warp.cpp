#include "core/warp.h"

#include <cmath>

namespace ears {

Vec2 squareToUniformDiskConcentric(Vec2 u) {
    // Shirley-Chiu concentric mapping: low distortion, so stratification survives.
    const float ox = 2.0f * u.x - 1.0f;
    const float oy = 2.0f * u.y - 1.0f;
    if (ox == 0 && oy == 0) return {0, 0};
    float r, theta;
    if (std::fabs(ox) > std::fabs(oy)) {
        r = ox;
        theta = (kPi / 4.0f) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2.0f - (kPi / 4.0f) * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

Vec3 squareToCosineHemisphere(Vec2 u) {
    const Vec2 d = squareToUniformDiskConcentric(u);
    const float z = safeSqrt(1.0f - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}

Vec3 squareToUniformSphere(Vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = safeSqrt(1.0f - z * z);
    const float phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 squareToUniformHemisphere(Vec2 u) {
    const float z = u.x;
    const float r = safeSqrt(1.0f - z * z);
    const float phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 squareToUniformCone(Vec2 u, float cosThetaMax) {
    const float cosTheta = (1.0f - u.x) + u.x * cosThetaMax;
    const float sinTheta = safeSqrt(1.0f - cosTheta * cosTheta);
    const float phi = kTwoPi * u.y;
    return {std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta};
}

float uniformConePdf(float cosThetaMax) { return 1.0f / (kTwoPi * (1.0f - cosThetaMax)); }

Vec2 squareToUniformTriangle(Vec2 u) {
    // Heitz 2019 low-distortion square-to-triangle map.
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

Vec3 sphericalDirection(float sinTheta, float cosTheta, float phi) {
    return {clampValue(sinTheta, -1.0f, 1.0f) * std::cos(phi),
            clampValue(sinTheta, -1.0f, 1.0f) * std::sin(phi), clampValue(cosTheta, -1.0f, 1.0f)};
}

}  // namespace ears
