// Small geometric helpers shared by the emitters.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace ears {

// Unit direction and distance from `from` to `to`, computed in double precision so that
// reference points very far from the light (|p| ~ 1e30) neither overflow the squared
// distance nor collapse the direction to zero. Returns false when the points coincide or
// the distance is not finite in float.
inline bool directionBetween(const Vec3& from, const Vec3& to, Vec3* dir, float* dist) {
    const double dx = double(to.x) - from.x, dy = double(to.y) - from.y, dz = double(to.z) - from.z;
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!(len > 0) || !std::isfinite(static_cast<float>(len))) return false;
    *dir = Vec3(float(dx / len), float(dy / len), float(dz / len));
    *dist = static_cast<float>(len);
    return true;
}

// Distance between two points in double precision (finite for any finite float inputs).
inline double distanceBetween(const Vec3& a, const Vec3& b) {
    const double dx = double(a.x) - b.x, dy = double(a.y) - b.y, dz = double(a.z) - b.z;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Infinite and directional lights place their "sampled point" beyond the scene's bounding
// sphere, as Mitsuba does: twice the larger of the radius and the reference's distance to
// the centre, so the point is outside the sphere even for references outside it.
inline Vec3 pointBeyondScene(const Vec3& ref, const Vec3& wi, const Vec3& center, float radius) {
    const double reach = std::max<double>(radius, distanceBetween(ref, center));
    const float d = static_cast<float>(std::min(2.0 * reach, 1e37));
    return ref + wi * d;
}

}  // namespace ears
