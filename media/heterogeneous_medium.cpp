#include "media/heterogeneous_medium.h"

#include <stdexcept>

namespace ears {

HeterogeneousMedium::HeterogeneousMedium(HeterogeneousMediumDesc desc)
    : Medium(MediumKind::Grid, desc.phase), desc_(std::move(desc)) {
    if (!desc_.phase) throw std::invalid_argument("heterogeneous medium without phase function");
    if (!(desc_.scale >= 0.0f) || !std::isfinite(desc_.scale))
        throw std::invalid_argument("heterogeneous medium scale must be finite and >= 0");
    const Rgb lo = desc_.density.minValue();
    if (lo.r < 0 || lo.g < 0 || lo.b < 0)
        throw std::invalid_argument("density grid has negative values");
    if (!desc_.density.maxValue().isFinite())
        throw std::invalid_argument("density grid has non-finite values");
    scaleRgb_ = Rgb(desc_.scale);
    const Rgb e = desc_.emission.maxValue();
    emissive_ = desc_.emissionScale > 0 && (e.r > 0 || e.g > 0 || e.b > 0);
    if (const SparseGrid* sparse = desc_.density.sparse()) {
        hierarchical_ = HierarchicalMajorants(*sparse);
        const float toCells = 1.0f / float(hierarchical_.cellVoxels());
        cellLo_ = desc_.density.indexLo() * toCells;
        cellHi_ = desc_.density.indexHi() * toCells;
    } else if (!desc_.density.isConstant()) {
        majorantGrid_ = MajorantGrid(desc_.density, desc_.majorantResolution);
    }
    indexMatrixNorm_ = desc_.density.worldToIndexNorm();
    indexOffsetNorm_ = desc_.density.worldToIndexOffsetNorm();
    bounds_ = desc_.density.worldBounds();
}

MajorantIterator HeterogeneousMedium::majorants(const Ray& ray, float tMin, float tMax) const {
    if (desc_.density.isConstant()) {
        const Rgb sigma = desc_.density.maxValue() * desc_.scale;
        return MajorantIterator::single(tMin, tMax, sigma, sigma);
    }
    // The ray in the grid's unit cube (the dense DDA's space) and in index coordinates (the
    // sparse one's, and the rounding bound's), mapped once.
    const GridField& field = desc_.density;
    const Vec3 oUnit = field.worldToUnitPoint(ray.o), dUnit = field.worldToUnitVector(ray.d);
    const Vec3 o = field.unitToIndex(oUnit), d = field.unitToIndexVector(dUnit);
    // A projective placement keeps the whole voxel of slack (no error bound is derived).
    const IndexRounding rounding =
        field.affine() ? indexRounding(ray.o, ray.d, o, d, indexMatrixNorm_, indexOffsetNorm_)
                       : IndexRounding{};
    if (field.sparse()) {
        const float toCells = 1.0f / float(hierarchical_.cellVoxels());
        return MajorantIterator::hierarchical(hierarchical_, o * toCells, d * toCells, cellLo_,
                                              cellHi_, tMin, tMax, scaleRgb_, rounding);
    }
    return MajorantIterator::dda(majorantGrid_, oUnit, dUnit, tMin, tMax, scaleRgb_, rounding);
}

}  // namespace ears
