// Shadow rays towards a light sample, robust at grazing angles and through null surfaces.
//
// A ray to a light point must stop before the light's own surface. Stopping a fixed
// distance short *along the ray* fails at grazing angles: the end then lies within rounding
// distance of the light's plane, and once the origin has been offset off a crossed null
// surface (which shifts the whole line sideways) the light occludes its own sample. A
// light a few millimetres above a fog boundary lost up to 40 % of its direct light to this.
// So the end point is moved off the light *along its normal*, towards the side the ray
// arrives from, and every continued segment is re-aimed at that same end point.
#pragma once

#include "core/vec.h"
#include "scene/emitter.h"
#include "scene/interaction.h"

namespace ears {

class ShadowTarget {
public:
    explicit ShadowTarget(const EmitterSample& es);

    bool atInfinity() const { return atInfinity_; }
    // The first segment from a point with no surface (a medium vertex).
    Ray from(const Vec3& p) const;
    // A segment leaving surface `si` (the shading point, or a null surface just crossed).
    Ray from(const SurfaceInteraction& si) const;

private:
    Vec3 end_;        // where a finite segment stops: just off the light's surface
    Vec3 direction_;  // lights at infinity: the fixed direction
    bool atInfinity_ = false;
};

}  // namespace ears
