#include "scene/medium_closure.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/mesh_data.h"
#include "scene/shape.h"

namespace ears {

namespace {

// Beyond this many triangles in one medium's boundary the check is skipped: its hash maps
// would take a noticeable share of the load's time and memory.
constexpr size_t kMaxCheckedTriangles = size_t(1) << 22;

// Welds positions that lie within `tolerance` of each other (on every axis) into one vertex
// id. Positions are hashed into cells 16 times the tolerance wide; a position looks in every
// cell its tolerance box touches (usually its own only), so two positions on either side of
// a cell face are still welded.
class VertexWelder {
public:
    VertexWelder(float tolerance, size_t expectedVertices)
        : tolerance_(tolerance), cell_(16.0f * tolerance) {
        positions_.reserve(expectedVertices);
        cells_.reserve(expectedVertices);
    }

    uint32_t id(const Vec3& p) {
        const int64_t lo[3] = {cellOf(p.x - tolerance_), cellOf(p.y - tolerance_),
                               cellOf(p.z - tolerance_)};
        const int64_t hi[3] = {cellOf(p.x + tolerance_), cellOf(p.y + tolerance_),
                               cellOf(p.z + tolerance_)};
        for (int64_t z = lo[2]; z <= hi[2]; ++z)
            for (int64_t y = lo[1]; y <= hi[1]; ++y)
                for (int64_t x = lo[0]; x <= hi[0]; ++x) {
                    const auto range = cells_.equal_range(key(x, y, z));
                    for (auto it = range.first; it != range.second; ++it) {
                        const Vec3& q = positions_[it->second];
                        if (std::fabs(q.x - p.x) <= tolerance_ &&
                            std::fabs(q.y - p.y) <= tolerance_ &&
                            std::fabs(q.z - p.z) <= tolerance_) {
                            return it->second;
                        }
                    }
                }
        const uint32_t next = uint32_t(positions_.size());
        positions_.push_back(p);
        cells_.emplace(key(cellOf(p.x), cellOf(p.y), cellOf(p.z)), next);
        return next;
    }

    const Vec3& position(uint32_t id) const { return positions_[id]; }

private:
    int64_t cellOf(float v) const { return int64_t(std::floor(double(v) / double(cell_))); }
    static uint64_t key(int64_t x, int64_t y, int64_t z) {
        // A hash key, not an index: collisions only cost a comparison.
        return uint64_t(x) * 0x9E3779B97F4A7C15ull ^ uint64_t(y) * 0xC2B2AE3D27D4EB4Full ^
               uint64_t(z) * 0x165667B19E3779F9ull;
    }

    float tolerance_, cell_;
    std::vector<Vec3> positions_;
    std::unordered_multimap<uint64_t, uint32_t> cells_;
};

}  // namespace

MediumClosure findMediumClosure(const std::vector<const Shape*>& shapes) {
    MediumClosure out;
    std::vector<const MeshData*> meshes;
    Bounds3 bounds;
    size_t triangles = 0;
    for (const Shape* s : shapes) {
        if (s->closure() == Shape::Closure::Open) ++out.openShapes;
        const MeshData* mesh = s->closure() == Shape::Closure::Triangles ? s->worldMesh() : nullptr;
        if (!mesh) continue;
        meshes.push_back(mesh);
        triangles += mesh->triangleCount();
        bounds.expand(s->bounds());
    }
    if (triangles == 0) return out;
    if (triangles > kMaxCheckedTriangles) {
        out.checked = false;
        return out;
    }
    // A millionth of the boundary's diagonal, and at least a few float steps at the largest
    // coordinate: pieces exported apart far from the origin differ by rounding there.
    const float diagonal = length(bounds.extent());
    const float reach =
        std::max({std::fabs(bounds.lo.x), std::fabs(bounds.lo.y), std::fabs(bounds.lo.z),
                  std::fabs(bounds.hi.x), std::fabs(bounds.hi.y), std::fabs(bounds.hi.z)});
    const float tolerance = std::max({diagonal * 1e-6f, 8.0f * FLT_EPSILON * reach, FLT_MIN});
    size_t vertices = 0;
    for (const MeshData* mesh : meshes) vertices += mesh->positions.size();
    VertexWelder welder(tolerance, vertices);
    // Each edge as (smaller id, larger id); sorted, an edge used once is an open one.
    std::vector<uint64_t> edges;
    edges.reserve(triangles * 3);
    std::vector<uint32_t> welded;
    for (const MeshData* mesh : meshes) {
        // Weld each stored vertex once: the corners that share it by index are one vertex.
        welded.resize(mesh->positions.size());
        for (size_t i = 0; i < mesh->positions.size(); ++i)
            welded[i] = welder.id(mesh->positions[i]);
        for (size_t t = 0; t < mesh->triangleCount(); ++t) {
            const uint32_t v[3] = {welded[mesh->indices[3 * t]], welded[mesh->indices[3 * t + 1]],
                                   welded[mesh->indices[3 * t + 2]]};
            // A triangle with two corners welded together has no area and closes nothing
            // (its two other edges are one edge twice, which would hide an open one).
            if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = std::min(v[k], v[(k + 1) % 3]);
                const uint32_t b = std::max(v[k], v[(k + 1) % 3]);
                edges.push_back((uint64_t(a) << 32) | b);
            }
        }
    }
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
        size_t j = i + 1;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1 && out.openEdges++ == 0) {
            const Vec3& a = welder.position(uint32_t(edges[i] >> 32));
            const Vec3& b = welder.position(uint32_t(edges[i] & 0xFFFFFFFFu));
            out.openEdgeExample = (a + b) * 0.5f;
        }
        i = j;
    }
    return out;
}

}  // namespace ears
