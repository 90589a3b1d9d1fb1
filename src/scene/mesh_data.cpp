#include "scene/mesh_data.h"

#include <cstring>
#include <unordered_map>
#include <vector>

namespace ears {

MeshData makeRectangleMesh() {
    MeshData m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    // Counter-clockwise seen from +z, so the geometric normal is +z.
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

MeshData makeCubeMesh() {
    MeshData m;
    // Each face has its own four vertices so that normals and uvs are per face. A face is
    // given by its outward normal n and two tangents (s, t) with s x t = n, which makes
    // the counter-clockwise order (-s-t, +s-t, +s+t, -s+t) face outwards.
    struct Face {
        Vec3 n, s, t;
    };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
    };
    const Vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const Face& f : faces) {
        const auto base = static_cast<uint32_t>(m.positions.size());
        for (const Vec2& c : corners) {
            m.positions.push_back(f.n + f.s * c.x + f.t * c.y);
            m.normals.push_back(f.n);
            m.uvs.push_back({(c.x + 1) * 0.5f, (c.y + 1) * 0.5f});
        }
        for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
    return m;
}

void computeVertexNormals(MeshData& mesh) {
    // Key vertices by their exact position bits.
    std::unordered_map<uint64_t, std::vector<uint32_t>> byPosition;
    auto key = [](const Vec3& p) {
        uint32_t b[3];
        std::memcpy(b, &p, sizeof b);
        uint64_t h = 1469598103934665603ULL;
        for (uint32_t v : b) h = (h ^ v) * 1099511628211ULL;
        return h;
    };
    std::vector<Vec3> accumulated(mesh.positions.size(), Vec3(0.0f));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const Vec3 n = normalize(cross(mesh.positions[i[1]] - mesh.positions[i[0]],
                                       mesh.positions[i[2]] - mesh.positions[i[0]]));
        if (!isFinite(n) || lengthSquared(n) == 0) continue;
        for (int k = 0; k < 3; ++k) {
            const Vec3 e1 = normalize(mesh.positions[i[(k + 1) % 3]] - mesh.positions[i[k]]);
            const Vec3 e2 = normalize(mesh.positions[i[(k + 2) % 3]] - mesh.positions[i[k]]);
            const float angle = safeAcos(dot(e1, e2));
            accumulated[i[k]] += n * angle;
        }
    }
    for (uint32_t v = 0; v < mesh.positions.size(); ++v)
        byPosition[key(mesh.positions[v])].push_back(v);
    mesh.normals.assign(mesh.positions.size(), Vec3(0, 0, 1));
    for (const auto& [k, verts] : byPosition) {
        (void)k;
        Vec3 sum(0.0f);
        for (uint32_t v : verts) sum += accumulated[v];
        const float len = length(sum);
        for (uint32_t v : verts) mesh.normals[v] = len > 0 ? sum / len : Vec3(0, 0, 1);
    }
}

}  // namespace ears
