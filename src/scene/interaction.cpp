#include "scene/interaction.h"

#include <cmath>

namespace ears {

float rayOffsetScale(const Vec3& p) {
    const float m = std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z)));
    return 1e-5f * (1.0f + m);
}

Vec3 SurfaceInteraction::spawnOrigin(const Vec3& w) const {
    const float eps = rayOffsetScale(p);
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

}  // namespace ears
