// Warps from the unit square to common domains, each with its density.
#pragma once

#include "core/vec.h"

namespace ears {

Vec2 squareToUniformDiskConcentric(Vec2 u);
Vec3 squareToCosineHemisphere(Vec2 u);
inline float cosineHemispherePdf(const Vec3& w) { return w.z > 0 ? w.z * kInvPi : 0.0f; }
Vec3 squareToUniformSphere(Vec2 u);
inline float uniformSpherePdf() { return kInvFourPi; }
Vec3 squareToUniformHemisphere(Vec2 u);
inline float uniformHemispherePdf(const Vec3& w) { return w.z > 0 ? kInvTwoPi : 0.0f; }
// Directions in the cone around +z with cos(theta) >= cosThetaMax, uniform in solid angle.
Vec3 squareToUniformCone(Vec2 u, float cosThetaMax);
float uniformConePdf(float cosThetaMax);
// Barycentric coordinates (b1, b2) uniform over a triangle.
Vec2 squareToUniformTriangle(Vec2 u);

// Spherical coordinates of a unit vector in Mitsuba's world convention.
Vec3 sphericalDirection(float sinTheta, float cosTheta, float phi);

}  // namespace ears
