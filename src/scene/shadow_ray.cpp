#include "scene/shadow_ray.h"

#include <cmath>

namespace ears {

ShadowTarget::ShadowTarget(const EmitterSample& es) : end_(es.p), direction_(es.wi) {
    atInfinity_ = !(es.dist < kInfinity);
    if (atInfinity_) return;
    // Lights with a surface report its normal; point and spot lights have none (n = 0)
    // and no geometry that could occlude them.
    if (lengthSquared(es.n) > 0) {
        const float eps = rayOffsetScale(es.p);
        end_ = es.p + es.n * (dot(es.n, es.wi) < 0 ? eps : -eps);
    }
}

Ray ShadowTarget::from(const Vec3& p) const {
    Ray r;
    r.o = p;
    r.tMin = 0;
    if (atInfinity_) {
        r.d = direction_;
        r.tMax = kInfinity;
        return r;
    }
    const Vec3 toEnd = end_ - p;
    const float dist = length(toEnd);
    r.d = dist > 0 ? toEnd / dist : direction_;
    r.tMax = dist;
    return r;
}

Ray ShadowTarget::from(const SurfaceInteraction& si) const {
    if (atInfinity_) return si.spawnRay(direction_);
    return from(si.spawnOrigin(end_ - si.p));
}

}  // namespace ears
