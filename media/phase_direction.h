// The direction wi at scattering cosine mu = dot(-wi, wo) around the travel direction -wo,
// at azimuth 2 pi u: shared by the phase functions that sample mu by inversion.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/vec.h"

namespace ears {

inline Vec3 directionFromScatteringCosine(const Vec3& wo, double mu, float u) {
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    const double phi = 2.0 * 3.14159265358979323846 * u;
    const Vec3 local(static_cast<float>(sinTheta * std::cos(phi)),
                     static_cast<float>(sinTheta * std::sin(phi)), static_cast<float>(mu));
    // Light leaves along wo after travelling along -wi: the angle between -wi and wo is
    // theta, so wi lies at angle theta around -wo.
    return normalize(Frame::fromNormal(-wo).toWorld(local));
}

}  // namespace ears
