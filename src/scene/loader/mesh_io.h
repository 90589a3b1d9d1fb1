// Readers for the triangle-mesh file formats Mitsuba scenes reference. Each throws
// InputError naming the file and what is wrong with it.
#pragma once

#include <string>

#include "scene/mesh_data.h"

namespace ears {

// Wavefront OBJ (through tinyobjloader); polygons are triangulated, and vertices are
// split where faces use different normal/uv indices for the same position.
MeshData readObjMesh(const std::string& path);
// Stanford PLY: ascii, binary_little_endian, binary_big_endian.
MeshData readPlyMesh(const std::string& path);
// Mitsuba's zlib-compressed `.serialized` format (versions 3 and 4), mesh number `index`.
// `faceNormals`, if given, receives the file's request for flat shading.
MeshData readSerializedMesh(const std::string& path, int index, bool* faceNormals = nullptr);

}  // namespace ears
