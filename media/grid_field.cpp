#include "media/grid_field.h"

#include <algorithm>

namespace ears {

GridField GridField::constant(const Rgb& value) {
    GridField f;
    f.constant_ = value;
    return f;
}

GridField::GridField(std::shared_ptr<const DenseGrid> grid, const Transform& unitToWorld,
                     SampleLayout layout)
    : grid_(std::move(grid)),
      unitToWorld_(unitToWorld),
      worldToUnit_(unitToWorld.inverse()),
      layout_(layout) {
    const int lo[3] = {0, 0, 0};
    const int hi[3] = {grid_->nx() - 1, grid_->ny() - 1, grid_->nz() - 1};
    setPlacement(lo, hi);
}

GridField::GridField(std::shared_ptr<const SparseGrid> grid, const Transform& unitToWorld,
                     SampleLayout layout)
    : sparse_(std::move(grid)),
      unitToWorld_(unitToWorld),
      worldToUnit_(unitToWorld.inverse()),
      layout_(layout) {
    // The unit cube spans the data window, not the brick-aligned grid.
    const int lo[3] = {sparse_->windowLo(0), sparse_->windowLo(1), sparse_->windowLo(2)};
    const int hi[3] = {sparse_->windowHi(0), sparse_->windowHi(1), sparse_->windowHi(2)};
    setPlacement(lo, hi);
}

void GridField::setPlacement(const int lo[3], const int hi[3]) {
    for (int a = 0; a < 3; ++a) {
        const float first = float(lo[a]), last = float(hi[a]);
        if (layout_ == SampleLayout::NodeCentred) {
            indexScale_[a] = last - first;
            indexOffset_[a] = first;
        } else {
            indexScale_[a] = last - first + 1;
            indexOffset_[a] = first - 0.5f;
        }
        indexLo_[a] = indexOffset_[a];
        indexHi_[a] = indexScale_[a] + indexOffset_[a];
    }
    const auto& w = worldToUnit_.matrix().m;
    affine_ = w[3][0] == 0 && w[3][1] == 0 && w[3][2] == 0 && w[3][3] == 1;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
            worldToUnitF_[r][c] = float(w[r][c]);
            worldToIndex_[r][c] =
                float(w[r][c] * indexScale_[r] + (c == 3 ? indexOffset_[r] : 0.0));
        }
}

Rgb GridField::maxValue() const {
    if (isConstant()) return constant_;
    const Rgb m = sparse_ ? Rgb(sparse_->maxValue()) : grid_->maxValue();
    return {std::max(m.r, 0.0f), std::max(m.g, 0.0f), std::max(m.b, 0.0f)};
}

Rgb GridField::minValue() const {
    if (isConstant()) return constant_;
    const Rgb m = sparse_ ? Rgb(sparse_->minValue()) : grid_->minValue();
    return {std::min(m.r, 0.0f), std::min(m.g, 0.0f), std::min(m.b, 0.0f)};
}

Bounds3 GridField::worldBounds() const {
    Bounds3 b;
    if (isConstant()) {
        b.lo = Vec3(-kInfinity);
        b.hi = Vec3(kInfinity);
        return b;
    }
    for (int i = 0; i < 8; ++i)
        b.expand(
            unitToWorld_.applyPoint(Vec3(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1))));
    return b;
}

}  // namespace ears
