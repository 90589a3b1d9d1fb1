// Whether a triangle and an axis-aligned box share a point, by the separating-axis theorem
// (Akenine-Moeller 2001): two convex sets are disjoint exactly when their projections on
// some axis are, and for a triangle and a box the axes that can separate them are the
// box's three face normals, the triangle's normal and the nine cross products of a
// triangle edge with a box axis. Both sets are closed: a triangle that only touches the
// box counts as overlapping. Also: whether a triangle lies in one of the box's face planes.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace ears {

inline bool triangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box) {
    const Vec3 centre = box.center();
    const Vec3 half = box.extent() * 0.5f;
    // Everything relative to the box's centre, so the box projects to [-r, r] on any axis.
    const Vec3 v[3] = {a - centre, b - centre, c - centre};
    const auto separates = [&](const Vec3& axis) {
        const float p0 = dot(v[0], axis), p1 = dot(v[1], axis), p2 = dot(v[2], axis);
        const float r =
            half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
        return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
    };
    for (int axis = 0; axis < 3; ++axis) {
        Vec3 n(0.0f);
        n[axis] = 1.0f;
        if (separates(n)) return false;
    }
    const Vec3 edges[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    if (separates(cross(edges[0], edges[1]))) return false;
    for (const Vec3& e : edges) {
        for (int axis = 0; axis < 3; ++axis) {
            Vec3 u(0.0f);
            u[axis] = 1.0f;
            // A zero cross product (an edge along a box axis) projects everything to 0 and
            // separates nothing: the face normals above cover that direction.
            if (separates(cross(e, u))) return false;
        }
    }
    return true;
}

// Whether all three vertices lie within `tolerance` of the plane where coordinate `axis`
// equals `plane`.
inline bool triangleInPlane(const Vec3& a, const Vec3& b, const Vec3& c, int axis, float plane,
                            float tolerance) {
    return std::abs(a[axis] - plane) <= tolerance && std::abs(b[axis] - plane) <= tolerance &&
           std::abs(c[axis] - plane) <= tolerance;
}

// Whether all three vertices lie within `tolerance` of the same face plane of the box (a
// boundary mesh drawn on the box's faces, which a ray inside the box meets only where it
// leaves the box).
inline bool triangleInBoxFacePlane(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box,
                                   float tolerance) {
    for (int axis = 0; axis < 3; ++axis)
        if (triangleInPlane(a, b, c, axis, box.lo[axis], tolerance) ||
            triangleInPlane(a, b, c, axis, box.hi[axis], tolerance))
            return true;
    return false;
}

// The face of the box that holds the whole triangle, within `tolerance` (of its plane and
// of its edges): 2 * axis for the face at box.lo[axis], 2 * axis + 1 for box.hi[axis];
// -1 when no face does. What tells a boundary drawn exactly on the box's faces.
inline int boxFaceHoldingTriangle(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box,
                                  float tolerance) {
    const auto withinFace = [&](const Vec3& p, int axis) {
        for (int other = 0; other < 3; ++other)
            if (other != axis &&
                (p[other] < box.lo[other] - tolerance || p[other] > box.hi[other] + tolerance))
                return false;
        return true;
    };
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            if (triangleInPlane(a, b, c, axis, side ? box.hi[axis] : box.lo[axis], tolerance) &&
                withinFace(a, axis) && withinFace(b, axis) && withinFace(c, axis))
                return 2 * axis + side;
        }
    }
    return -1;
}

}  // namespace ears
