#include "scene/mesh_data.h"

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

}  // namespace ears
