#include "scene/surface_free_box.h"

#include <algorithm>

#include "scene/interaction.h"

namespace ears {

Vec3 SurfaceFreeBox::originPastExit(const Ray& ray, float tExit) const {
    // The face left through is the one whose slab the ray leaves first.
    int axis = 0;
    float first = kInfinity;
    for (int a = 0; a < 3; ++a) {
        float t = kInfinity;
        if (ray.d[a] > 0.0f) t = (box.hi[a] - ray.o[a]) / ray.d[a];
        if (ray.d[a] < 0.0f) t = (box.lo[a] - ray.o[a]) / ray.d[a];
        if (t < first) {
            first = t;
            axis = a;
        }
    }
    // Snapped onto the face: the rounding of ray.at(tExit) must not leave the point inside.
    Vec3 p = minVec(maxVec(ray.at(tExit), box.lo), box.hi);
    const bool up = ray.d[axis] > 0.0f;
    p[axis] = up ? box.hi[axis] : box.lo[axis];
    const float offset = rayOffsetScale(p);
    p[axis] += up ? offset : -offset;
    return p;
}

}  // namespace ears
