// A box inside a grid medium that no surface enters (found by Scene::build): a ray that
// starts inside it, in that medium, can be walked to the box's exit before the scene is
// queried, and needs no query at all where the walk ends inside.
#pragma once

#include "core/vec.h"

namespace ears {

class Medium;

struct SurfaceFreeBox {
    const Medium* medium = nullptr;
    Bounds3 box;
    // The medium's boundary is exactly the box's six faces: null surfaces without emitters,
    // normals pointing out of the box, one exterior medium, and no other surface touches
    // the box. A ray that leaves the box then crosses into `outside` where it leaves, as
    // the scene query would find, and that query can be skipped too.
    bool exitCrossesBoundary = false;
    const Medium* outside = nullptr;
    // With exitCrossesBoundary: the boundary's shapes are the only surfaces in the scene a
    // shadow ray can pass. A ray that left the (convex) box meets none of them again, so
    // past the crossing one any-hit query decides its visibility, all in `outside`.
    bool onlyPassThrough = false;

    // Where a ray leaving the box at `tExit` (its distance to the box's exit) goes on from:
    // the exit point on the face it leaves through, offset out of the box as a ray spawned
    // from that face would be (SurfaceInteraction::spawnOrigin).
    Vec3 originPastExit(const Ray& ray, float tExit) const;
};

}  // namespace ears
