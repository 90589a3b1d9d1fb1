#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "scene/loader/mesh_io.h"

namespace ears {

namespace {
// tinyobjloader reads a malformed coordinate ("v 0 abc 0") as 0 and "nan" as NaN without a
// word, so the vertex lines are checked first: every coordinate a finite number.
void checkObjCoordinates(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        std::istringstream tokens(line);
        std::string keyword;
        if (!(tokens >> keyword) || (keyword != "v" && keyword != "vn" && keyword != "vt"))
            continue;
        for (std::string token; tokens >> token;) {
            if (token[0] == '#') break;  // a comment ends the line
            char* end = nullptr;
            const double value = std::strtod(token.c_str(), &end);
            if (end != token.c_str() + token.size() || !std::isfinite(value))
                throw InputError(path + ":" + std::to_string(number) + ": '" + keyword +
                                 "' expects finite numbers, got '" + token + "'");
        }
    }
}
}  // namespace

MeshData readObjMesh(const std::string& path) {
    checkObjCoordinates(path);
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config))
        throw InputError(path + ": cannot read OBJ file: " + reader.Error());
    const tinyobj::attrib_t& attrib = reader.GetAttrib();

    MeshData mesh;
    // One output vertex per distinct (position, normal, uv) index triple.
    std::map<std::tuple<int, int, int>, uint32_t> vertexOf;
    bool allHaveNormals = true, allHaveUvs = true;
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        for (const tinyobj::index_t& idx : shape.mesh.indices) {
            allHaveNormals = allHaveNormals && idx.normal_index >= 0;
            allHaveUvs = allHaveUvs && idx.texcoord_index >= 0;
        }
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const tinyobj::mesh_t& m = shape.mesh;
        size_t offset = 0;
        for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
            const size_t n = m.num_face_vertices[f];
            if (n != 3) {  // degenerate faces (lines, points) after triangulation
                offset += n;
                continue;
            }
            for (size_t k = 0; k < 3; ++k) {
                const tinyobj::index_t idx = m.indices[offset + k];
                const int ni = allHaveNormals ? idx.normal_index : -1;
                const int ti = allHaveUvs ? idx.texcoord_index : -1;
                const auto key = std::make_tuple(idx.vertex_index, ni, ti);
                auto it = vertexOf.find(key);
                if (it == vertexOf.end()) {
                    if (idx.vertex_index < 0 ||
                        3 * size_t(idx.vertex_index) + 2 >= attrib.vertices.size())
                        throw InputError(path + ": face refers to a missing vertex");
                    const auto id = static_cast<uint32_t>(mesh.positions.size());
                    const tinyobj::real_t* v = &attrib.vertices[3 * size_t(idx.vertex_index)];
                    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
                        throw InputError(path + ": vertex " +
                                         std::to_string(int64_t(idx.vertex_index) + 1) +
                                         " is not finite");
                    mesh.positions.push_back({float(v[0]), float(v[1]), float(v[2])});
                    if (ni >= 0 && 3 * size_t(ni) + 2 >= attrib.normals.size())
                        throw InputError(path + ": face refers to missing normal " +
                                         std::to_string(int64_t(ni) + 1) + " (the file has " +
                                         std::to_string(attrib.normals.size() / 3) + ")");
                    if (ti >= 0 && 2 * size_t(ti) + 1 >= attrib.texcoords.size())
                        throw InputError(path + ": face refers to missing texture coordinate " +
                                         std::to_string(int64_t(ti) + 1) + " (the file has " +
                                         std::to_string(attrib.texcoords.size() / 2) + ")");
                    if (ni >= 0) {
                        const tinyobj::real_t* nn = &attrib.normals[3 * size_t(ni)];
                        mesh.normals.push_back({float(nn[0]), float(nn[1]), float(nn[2])});
                    }
                    if (ti >= 0) {
                        const tinyobj::real_t* t = &attrib.texcoords[2 * size_t(ti)];
                        mesh.uvs.push_back({float(t[0]), float(t[1])});
                    }
                    it = vertexOf.emplace(key, id).first;
                }
                mesh.indices.push_back(it->second);
            }
            offset += n;
        }
    }
    if (mesh.indices.empty()) throw InputError(path + ": the OBJ file contains no triangles");
    return mesh;
}

}  // namespace ears
