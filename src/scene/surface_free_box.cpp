#include "scene/surface_free_box.h"

#include <algorithm>
#include <cmath>

#include "scene/interaction.h"

namespace ears {

Vec3 SurfaceFreeBox::originPastExit(const Ray& ray, float tExit) const {
    // The face left through is the one the exit point lies on: the nearest face plane
    // ahead along an axis (no divisions; at an edge either face will do).
    const Vec3 exit = ray.at(tExit);
    int axis = 0;
    float nearest = kInfinity;
    for (int a = 0; a < 3; ++a) {
        if (ray.d[a] == 0.0f) continue;
        const float gap = std::abs((ray.d[a] > 0.0f ? box.hi[a] : box.lo[a]) - exit[a]);
        if (gap < nearest) {
            nearest = gap;
            axis = a;
        }
    }
    // Snapped onto the face: the rounding of ray.at(tExit) must not leave the point inside.
    Vec3 p = minVec(maxVec(exit, box.lo), box.hi);
    const bool up = ray.d[axis] > 0.0f;
    p[axis] = up ? box.hi[axis] : box.lo[axis];
    const float offset = rayOffsetScale(p);
    p[axis] += up ? offset : -offset;
    return p;
}

}  // namespace ears
