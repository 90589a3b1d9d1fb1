// What a ray hit: position, normals, local shading frame and the hit shape.
#pragma once

#include "core/frame.h"
#include "core/vec.h"

namespace ears {

class Shape;

// Distance by which rays leave a surface at `p`. It grows with |p| because float spacing
// does: a fixed epsilon would self-intersect far from the origin or leak near it.
float rayOffsetScale(const Vec3& p);

struct SurfaceInteraction {
    Vec3 p;         // world position
    float t = 0;    // ray distance
    Vec3 ng;        // geometric normal (unit, the shape's outward side, after flip_normals)
    Frame shading;  // shading frame; shading.n is the (interpolated) shading normal
    Vec2 uv;        // surface parameterization for textures
    Vec3 wo;        // world direction back towards the ray origin (unit)
    const Shape* shape = nullptr;
    unsigned primId = 0;

    // Offsets a ray origin off the surface along the geometric normal, on the side of `w`.
    Vec3 spawnOrigin(const Vec3& w) const;
    Ray spawnRay(const Vec3& w) const;
};

}  // namespace ears
