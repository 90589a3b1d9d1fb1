// Whether the surfaces that bound a medium (those with it on one side) close around it.
// Media switch where a ray crosses a boundary (Mitsuba's rule), so a medium bounded by an
// open surface (a disk, a mesh with a hole, a box missing a face) is entered or left by
// every ray that passes its open edge without crossing: the medium leaks, silently.
// Scene::build warns.
#pragma once

#include <cstddef>
#include <vector>

#include "core/vec.h"

namespace ears {

class Shape;

struct MediumClosure {
    size_t openEdges = 0;   // triangle edges used by one triangle only, after welding
    size_t openShapes = 0;  // analytic shapes that do not close (disks)
    Vec3 openEdgeExample;   // the midpoint of one open edge, for the message
    bool checked = true;    // false: too many triangles to check at load
};

// The closure of the union of `shapes` (the boundary pieces of one medium). Vertices of
// different pieces that lie within a millionth of the pieces' diagonal of each other (and
// at least 8 float steps at their largest coordinate) are one vertex, so a box drawn as six
// separate rectangles is closed. T-junctions (a face tessellated apart from its neighbour)
// count as open edges.
MediumClosure findMediumClosure(const std::vector<const Shape*>& shapes);

}  // namespace ears
