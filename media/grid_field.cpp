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
    const float res[3] = {float(grid_->nx()), float(grid_->ny()), float(grid_->nz())};
    for (int a = 0; a < 3; ++a) {
        if (layout == SampleLayout::NodeCentred) {
            indexScale_[a] = res[a] - 1;
            indexOffset_[a] = 0;
        } else {
            indexScale_[a] = res[a];
            indexOffset_[a] = -0.5f;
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
    if (!grid_) return constant_;
    const Rgb m = grid_->maxValue();
    return {std::max(m.r, 0.0f), std::max(m.g, 0.0f), std::max(m.b, 0.0f)};
}

Rgb GridField::minValue() const {
    if (!grid_) return constant_;
    const Rgb m = grid_->minValue();
    return {std::min(m.r, 0.0f), std::min(m.g, 0.0f), std::min(m.b, 0.0f)};
}

Bounds3 GridField::worldBounds() const {
    Bounds3 b;
    if (!grid_) {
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
