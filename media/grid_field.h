// A scalar or RGB field in world space: a constant, or a DenseGrid placed in the world by
// a transform of its unit cube. This is what a medium evaluates per point; the scene-file
// level description (file bounds, use_grid_bbox, the volume's to_world) is VolumeGrid.
#pragma once

#include <memory>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "media/dense_grid.h"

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

    bool isConstant() const { return !grid_; }
    // Value at a world point: 0 outside the placed unit cube (constant fields are infinite).
    Rgb eval(const Vec3& pWorld) const {
        if (!grid_) return constant_;
        return evalUnit(worldToUnit_.applyPoint(pWorld));
    }
    // Value at unit-cube coordinates of the grid.
    Rgb evalUnit(const Vec3& u) const {
        if (!(u.x >= 0 && u.x <= 1 && u.y >= 0 && u.y <= 1 && u.z >= 0 && u.z <= 1))
            return Rgb(0.0f);
        return nearest_ ? grid_->lookupNearest(unitToIndex(u)) : grid_->lookup(unitToIndex(u));
    }
    // Nearest-voxel instead of trilinear reconstruction (the majorant grid's one-voxel
    // slack bounds both).
    void setNearest(bool nearest) { nearest_ = nearest; }
    bool nearest() const { return nearest_; }
    // Continuous index coordinates (voxel centres at integers) of a unit-cube point.
    Vec3 unitToIndex(const Vec3& u) const { return u * indexScale_ + indexOffset_; }

    const DenseGrid* grid() const { return grid_.get(); }
    const std::shared_ptr<const DenseGrid>& gridRef() const { return grid_; }
    const Transform& worldToUnit() const { return worldToUnit_; }
    const Transform& unitToWorld() const { return unitToWorld_; }
    SampleLayout layout() const { return layout_; }
    // Largest / smallest value anywhere (the constant, or over the grid and 0 outside it).
    Rgb maxValue() const;
    Rgb minValue() const;
    // World bounds of the placed unit cube (infinite for constants).
    Bounds3 worldBounds() const;

private:
    std::shared_ptr<const DenseGrid> grid_;
    Rgb constant_{0.0f};
    Transform unitToWorld_, worldToUnit_;
    SampleLayout layout_ = SampleLayout::NodeCentred;
    bool nearest_ = false;
    Vec3 indexScale_{1.0f}, indexOffset_{0.0f};
};

}  // namespace ears
