// A grid medium: sigma_t(p) = scale * density(p) (density with 1 or 3 channels),
// sigma_s = albedo(p) * sigma_t, sigma_a = sigma_t - sigma_s, optional emitted radiance
// Le(p) = emissionScale * emission(p). All fields are already placed in world space (the
// factory composes the volume's and the medium's/shape's to_world). Free-flight sampling
// walks a MajorantGrid of a dense density, the HierarchicalMajorants of a sparse one, each
// with cells of the size its walks are measured to take the fewest steps with
// (media/majorant_walk_cost.h); a constant density needs no grid at all.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>

#include "core/math.h"

#include "media/grid_field.h"
#include "media/majorant_grid.h"
#include "media/medium.h"

namespace ears {

struct HeterogeneousMediumDesc {
    GridField density;                                  // values must be >= 0
    float scale = 1.0f;                                 // multiplies density into sigma_t
    GridField albedo = GridField::constant(Rgb(1.0f));  // clamped to [0, 1] per lookup
    GridField emission;                                 // radiance; the zero field = not emissive
    float emissionScale = 1.0f;
    PhaseRef phase;
    int majorantResolution = 0;  // cells per axis of a dense grid's majorants; 0 = adaptive
    // Majorant cells by the fixed rules alone (a sparse grid's by memory, a dense grid's
    // of about 4 voxels), not also by the estimated walk cost (media/majorant_walk_cost.h);
    // for tests.
    bool fixedMajorantCells = false;
};

class HeterogeneousMedium final : public Medium {
public:
    // Throws std::invalid_argument for negative densities / scale or a missing phase.
    explicit HeterogeneousMedium(HeterogeneousMediumDesc desc);

    std::string typeName() const override { return "heterogeneous"; }
    bool isHomogeneous() const override { return false; }
    bool isEmissive() const override { return emissive_; }
    // Inline: the tracking loops call it at every tentative collision (media/tracking.h).
    EARS_ALWAYS_INLINE MediumSample at(const Vec3& p) const override {
        MediumSample s;
        const Rgb sigmaT = desc_.density.eval(p) * desc_.scale;
        if (sigmaT.isBlack()) return s;  // empty space: skip the albedo and emission lookups
        Rgb a = desc_.albedo.eval(p);
        for (int c = 0; c < 3; ++c) a[c] = clampValue(a[c], 0.0f, 1.0f);
        s.sigmaS = sigmaT * a;
        s.sigmaA = sigmaT - s.sigmaS;
        for (int c = 0; c < 3; ++c) s.sigmaA[c] = std::max(s.sigmaA[c], 0.0f);
        if (emissive_) s.Le = desc_.emission.eval(p) * desc_.emissionScale;
        return s;
    }
    MajorantIterator majorants(const Ray& ray, float tMin, float tMax) const override;
    Bounds3 bounds() const override { return bounds_; }

    const MajorantGrid& majorantGrid() const { return majorantGrid_; }
    const HierarchicalMajorants& hierarchicalMajorants() const { return hierarchical_; }
    const HeterogeneousMediumDesc& desc() const { return desc_; }

private:
    // The estimate that picks the majorant cells' size: lines through the bounds, and
    // what a null collision costs in majorant segment steps (measured on the cloud and
    // dense-cloud scenes, docs/performance.md, "Majorant cells by the walks' cost").
    static constexpr int kCostLines = 1024;
    static constexpr uint64_t kCostSeed = 0x6d616a6f72616e74ULL;
    static constexpr double kNullCollisionInSegments = 3.4;
    void useHierarchical(HierarchicalMajorants majorants);

    HeterogeneousMediumDesc desc_;
    MajorantGrid majorantGrid_;
    HierarchicalMajorants hierarchical_;
    Vec3 cellLo_, cellHi_;  // the density's index box in majorant cells
    // The density's world -> index map norms, for IndexRounding (affine placements).
    float indexMatrixNorm_ = 0, indexOffsetNorm_ = 0;
    Rgb scaleRgb_;
    bool emissive_ = false;
    Bounds3 bounds_;
};

}  // namespace ears
