#include <tiny_obj_loader.h>

#include <map>
#include <tuple>

#include "core/error.h"
#include "scene/loader/mesh_io.h"

namespace ears {

MeshData readObjMesh(const std::string& path) {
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
                        size_t(3 * idx.vertex_index + 2) >= attrib.vertices.size())
                        throw InputError(path + ": face refers to a missing vertex");
                    const auto id = static_cast<uint32_t>(mesh.positions.size());
                    const tinyobj::real_t* v = &attrib.vertices[size_t(3 * idx.vertex_index)];
                    mesh.positions.push_back({float(v[0]), float(v[1]), float(v[2])});
                    if (ni >= 0) {
                        const tinyobj::real_t* nn = &attrib.normals[size_t(3 * ni)];
                        mesh.normals.push_back({float(nn[0]), float(nn[1]), float(nn[2])});
                    }
                    if (ti >= 0) {
                        const tinyobj::real_t* t = &attrib.texcoords[size_t(2 * ti)];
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
