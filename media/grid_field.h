// A scalar or RGB field in world space: a constant, or a DenseGrid or (single-channel)
// SparseGrid placed in the world by a transform of its unit cube. This is what a medium evaluates
// per point; the scene-file level description (file bounds, use_grid_bbox, the volume's to_world)
// is VolumeGrid.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "media/dense_grid.h"
#include "media/sparse_grid.h"

namespace ears {

// How voxel samples sit in the unit cube. Node-centred (Mitsuba 0.5/0.6, OpenVDB after
// conversion here): voxel 0 at u = 0 and voxel n-1 at u = 1. Cell-centred (Mitsuba 3):
// voxel i at u = (i + 0.5) / n, values clamped to the edge voxel up to the cube faces.
enum class SampleLayout { NodeCentred, CellCentred };

class GridField {
public:
    // The zero field.
    GridField() = default;
    static GridField constant(const Rgb& value);
    GridField(std::shared_ptr<const DenseGrid> grid, const Transform& unitToWorld,
              SampleLayout layout);
    GridField(std::shared_ptr<const SparseGrid> grid, const Transform& unitToWorld,
              SampleLayout layout);

    bool isConstant() const { return !grid_ && !sparse_; }
    // Value at a world point: 0 outside the placed unit cube (constant fields are infinite).
    // An affine placement (every one a scene file can make) maps the point straight to
    // index coordinates in float, a dozen flops; a projective one goes through the exact
    // double-precision transform.
    EARS_ALWAYS_INLINE Rgb eval(const Vec3& pWorld) const {
        if (isConstant()) return constant_;
        if (!affine_) return evalUnit(worldToUnit_.applyPoint(pWorld));
        const Vec3 i = worldToIndex(pWorld);
        if (!(i.x >= indexLo_.x && i.x <= indexHi_.x && i.y >= indexLo_.y && i.y <= indexHi_.y &&
              i.z >= indexLo_.z && i.z <= indexHi_.z))
            return Rgb(0.0f);
        return lookupIndex(i);
    }
    // Value at unit-cube coordinates of the grid.
    Rgb evalUnit(const Vec3& u) const {
        if (!(u.x >= 0 && u.x <= 1 && u.y >= 0 && u.y <= 1 && u.z >= 0 && u.z <= 1))
            return Rgb(0.0f);
        return lookupIndex(unitToIndex(u));
    }
    // Nearest-voxel instead of trilinear reconstruction (the majorant grid's one-voxel
    // slack bounds both).
    void setNearest(bool nearest) { nearest_ = nearest; }
    bool nearest() const { return nearest_; }
    // Continuous index coordinates (voxel centres at integers) of a unit-cube point.
    Vec3 unitToIndex(const Vec3& u) const { return u * indexScale_ + indexOffset_; }
    // A unit-cube direction in index coordinates.
    Vec3 unitToIndexVector(const Vec3& d) const { return d * indexScale_; }
    // A world ray in index coordinates (t stays the world parameter).
    void worldToIndexRay(const Vec3& o, const Vec3& d, Vec3& oIndex, Vec3& dIndex) const {
        oIndex = unitToIndex(worldToUnitPoint(o));
        dIndex = unitToIndexVector(worldToUnitVector(d));
    }
    // Whether the placement is affine (float world -> index map), and that map's norms:
    // the largest row sum of |M| and the largest |b| of index = M world + b (0 if not affine).
    bool affine() const { return affine_; }
    float worldToIndexNorm() const {
        float n = 0;
        for (const auto& row : worldToIndex_)
            n = std::max(n, std::abs(row[0]) + std::abs(row[1]) + std::abs(row[2]));
        return n;
    }
    float worldToIndexOffsetNorm() const {
        return std::max({std::abs(worldToIndex_[0][3]), std::abs(worldToIndex_[1][3]),
                         std::abs(worldToIndex_[2][3])});
    }
    // The placed unit cube in index coordinates.
    const Vec3& indexLo() const { return indexLo_; }
    const Vec3& indexHi() const { return indexHi_; }
    // World point / direction -> the grid's unit cube (float for affine placements).
    Vec3 worldToUnitPoint(const Vec3& p) const {
        if (!affine_) return worldToUnit_.applyPoint(p);
        const auto& m = worldToUnitF_;
        return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
                m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
                m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
    }
    Vec3 worldToUnitVector(const Vec3& d) const {
        if (!affine_) return worldToUnit_.applyVector(d);
        const auto& m = worldToUnitF_;
        return {m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z,
                m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z,
                m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z};
    }
    // World point -> continuous index coordinates (affine placements only).
    Vec3 worldToIndex(const Vec3& p) const {
        const auto& m = worldToIndex_;
        return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
                m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
                m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
    }

    // The dense grid, or null for constant and sparse fields.
    const DenseGrid* grid() const { return grid_.get(); }
    const std::shared_ptr<const DenseGrid>& gridRef() const { return grid_; }
    // The sparse grid, or null.
    const SparseGrid* sparse() const { return sparse_.get(); }
    const Transform& worldToUnit() const { return worldToUnit_; }
    const Transform& unitToWorld() const { return unitToWorld_; }
    SampleLayout layout() const { return layout_; }
    // Largest / smallest value anywhere (the constant, or over the grid and 0 outside it).
    Rgb maxValue() const;
    Rgb minValue() const;
    // World bounds of the placed unit cube (infinite for constants).
    Bounds3 worldBounds() const;

private:
    // Index coordinates of the unit cube: voxels lo .. hi per axis, as `layout_` places them.
    void setPlacement(const int lo[3], const int hi[3]);
    EARS_ALWAYS_INLINE Rgb lookupIndex(const Vec3& i) const {
        if (sparse_) return Rgb(nearest_ ? sparse_->lookupNearest(i) : sparse_->lookup(i));
        return nearest_ ? grid_->lookupNearest(i) : grid_->lookup(i);
    }

    std::shared_ptr<const DenseGrid> grid_;
    std::shared_ptr<const SparseGrid> sparse_;
    Rgb constant_{0.0f};
    Transform unitToWorld_, worldToUnit_;
    SampleLayout layout_ = SampleLayout::NodeCentred;
    bool nearest_ = false;
    Vec3 indexScale_{1.0f}, indexOffset_{0.0f};
    // The unit cube in index coordinates, and world -> index as one float 3x4 matrix.
    Vec3 indexLo_{0.0f}, indexHi_{0.0f};
    float worldToIndex_[3][4] = {};
    float worldToUnitF_[3][4] = {};
    bool affine_ = false;
};

}  // namespace ears
