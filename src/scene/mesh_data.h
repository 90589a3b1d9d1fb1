// Triangle mesh data as read from a file (object space), before it becomes a Shape.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace ears {

struct MeshData {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;      // per vertex, empty when the file has none
    std::vector<Vec2> uvs;          // per vertex, empty when the file has none
    std::vector<uint32_t> indices;  // 3 per triangle
    size_t triangleCount() const { return indices.size() / 3; }
};

// Mitsuba's built-in shapes as meshes: rectangle [-1,1]^2 at z = 0 facing +z, and the cube
// [-1,1]^3 with outward faces.
MeshData makeRectangleMesh();
// Smooth per-vertex normals: angle-weighted face normals (Thurmer and Wuthrich 1998),
// summed over all vertices at the same position so split vertices share a normal.
void computeVertexNormals(MeshData& mesh);
MeshData makeCubeMesh();

}  // namespace ears
