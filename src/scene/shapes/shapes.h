// Constructors of the concrete shapes. Triangle meshes use Embree's triangle geometry;
// spheres and disks are analytic Embree user geometries (exact silhouettes, exact
// solid-angle sampling for spherical lights).
#pragma once

#include "core/transform.h"
#include "scene/mesh_data.h"
#include "scene/shape.h"

namespace ears {

// `faceNormals` ignores the file's vertex normals; `flipNormals` flips both the geometric
// and the shading normal (and with them the emitting side of an area light).
ShapeRef makeTriangleMesh(MeshData data, const Transform& toWorld, bool flipNormals,
                          bool faceNormals);
// Mitsuba's sphere: `center`/`radius` in object space, then to_world (uniform scale only).
ShapeRef makeSphere(const Vec3& center, float radius, const Transform& toWorld, bool flipNormals);
// Mitsuba's disk: the unit disk at z = 0 facing +z, then to_world.
ShapeRef makeDisk(const Transform& toWorld, bool flipNormals);

}  // namespace ears
