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
    // The azimuth in float: u has float resolution, and the direction is stored in float.
    const float phi = 6.28318530717958647692f * u;
    const Vec3 local(static_cast<float>(sinTheta * double(std::cos(phi))),
                     static_cast<float>(sinTheta * double(std::sin(phi))), static_cast<float>(mu));
    // Light leaves along wo after travelling along -wi: the angle between -wi and wo is
    // theta, so wi lies at angle theta around -wo.
    return normalize(Frame::fromNormal(-wo).toWorld(local));
}

}  // namespace ears
