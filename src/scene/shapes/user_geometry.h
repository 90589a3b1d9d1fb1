// Glue between analytic shapes and Embree 3 user geometry. Renderer rays are always
// traced one at a time (rtcIntersect1/rtcOccluded1), so callbacks see N == 1.
#pragma once

#include <embree3/rtcore.h>

#include "core/vec.h"

namespace ears {

// An analytic shape implements these two; the glue handles Embree's ray/hit layout.
class AnalyticGeometry {
public:
    virtual ~AnalyticGeometry() = default;
    // Closest hit distance in (tMin, tMax), or a negative value for no hit.
    virtual float intersectDistance(const Vec3& o, const Vec3& d, float tMin, float tMax) const = 0;
    virtual Bounds3 analyticBounds() const = 0;
};

// Creates, commits and attaches the user geometry; returns its geometry id.
unsigned attachUserGeometry(RTCDevice device, RTCScene scene, const AnalyticGeometry* shape);

}  // namespace ears
