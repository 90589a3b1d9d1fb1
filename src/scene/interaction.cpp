#include "scene/interaction.h"

#include <cmath>

namespace ears {

namespace {
// Offset proportional to the position's magnitude: float spacing grows with |p|, so a
// fixed epsilon would either self-intersect far from the origin or leak near it.
float offsetScale(const Vec3& p) {
    const float m = std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z)));
    return 1e-5f * (1.0f + m);
}
}  // namespace

Vec3 SurfaceInteraction::spawnOrigin(const Vec3& w) const {
    const float eps = offsetScale(p);
    return p + ng * (dot(w, ng) > 0 ? eps : -eps);
}

Ray SurfaceInteraction::spawnRay(const Vec3& w) const {
    Ray r;
    r.o = spawnOrigin(w);
    r.d = w;
    r.tMin = 0;
    r.tMax = kInfinity;
    return r;
}

Ray SurfaceInteraction::spawnRayTo(const Vec3& target) const {
    Ray r;
    const Vec3 toTarget = target - p;
    r.o = spawnOrigin(toTarget);
    const Vec3 d = target - r.o;
    const float dist = length(d);
    r.d = d / dist;
    r.tMin = 0;
    // Stop short of the target so the light's own surface does not occlude it.
    r.tMax = dist - 2.0f * offsetScale(target);
    return r;
}

}  // namespace ears
