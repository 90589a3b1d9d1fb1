#include "media/heterogeneous_medium.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/log.h"

#include "media/majorant_walk_cost.h"

namespace ears {

namespace {

std::string formatSteps(double steps) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", steps);
    return text;
}

}  // namespace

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
    // Each is finite, but their product (the extinction) may not be.
    if (!(desc_.density.maxValue() * desc_.scale).isFinite()) {
        char message[160];
        std::snprintf(message, sizeof message,
                      "the extinction, scale %g x the density grid's largest value %g, "
                      "overflows; expected a finite product (below 3.4e38)",
                      double(desc_.scale), double(desc_.density.maxValue().maxValue()));
        throw std::invalid_argument(message);
    }
    scaleRgb_ = Rgb(desc_.scale);
    const Rgb e = desc_.emission.maxValue();
    emissive_ = desc_.emissionScale > 0 && (e.r > 0 || e.g > 0 || e.b > 0);
    // Set before the majorants: the walk-cost estimate below walks this medium.
    indexMatrixNorm_ = desc_.density.worldToIndexNorm();
    indexOffsetNorm_ = desc_.density.worldToIndexOffsetNorm();
    bounds_ = desc_.density.worldBounds();
    // Steps per line the walks take with the majorants in place (media/majorant_walk_cost.h).
    const auto walkSteps = [this] {
        return estimateMajorantWalkCost(*this, kCostLines, kCostSeed)
            .steps(kNullCollisionInSegments);
    };
    if (const SparseGrid* sparse = desc_.density.sparse()) {
        useHierarchical(HierarchicalMajorants(*sparse));
        // Where 4-voxel cells fit in memory, 8-voxel ones may still walk faster: a thin
        // medium crosses half as many cells for few more null collisions.
        if (hierarchical_.cellVoxels() == 4 && !desc_.fixedMajorantCells) {
            const double fineSteps = walkSteps();
            HierarchicalMajorants fineCells = std::move(hierarchical_);
            useHierarchical(HierarchicalMajorants(*sparse, 3));
            const double coarseSteps = walkSteps();
            if (!(coarseSteps < fineSteps)) useHierarchical(std::move(fineCells));
            logInfo("sparse grid majorants: cells of " +
                    std::to_string(hierarchical_.cellVoxels()) + " voxels (estimated " +
                    formatSteps(fineSteps) + " segment steps per line with 4-voxel cells, " +
                    formatSteps(coarseSteps) + " with 8)");
        }
    } else if (!desc_.density.isConstant()) {
        majorantGrid_ = MajorantGrid(desc_.density, desc_.majorantResolution);
        // Unless the scene sets the resolution: cells of about 4, 8 or 16 voxels, whichever
        // the walks take the fewest steps with (the finer on a tie).
        if (desc_.majorantResolution == 0 && !desc_.fixedMajorantCells) {
            double bestSteps = walkSteps();
            int bestVoxels = 4;
            std::string estimates = formatSteps(bestSteps) + " with 4";
            for (const int cellVoxels : {8, 16}) {
                MajorantGrid best = std::move(majorantGrid_);
                majorantGrid_ = MajorantGrid(desc_.density, 0, cellVoxels);
                const double steps = walkSteps();
                estimates += ", " + formatSteps(steps) + " with " + std::to_string(cellVoxels);
                if (steps < bestSteps) {
                    bestSteps = steps;
                    bestVoxels = cellVoxels;
                } else {
                    majorantGrid_ = std::move(best);
                }
            }
            logInfo("grid majorants: " + std::to_string(majorantGrid_.res(0)) + "x" +
                    std::to_string(majorantGrid_.res(1)) + "x" +
                    std::to_string(majorantGrid_.res(2)) + " cells of about " +
                    std::to_string(bestVoxels) +
                    " voxels (estimated segment steps per line: " + estimates + ")");
        }
    }
}

void HeterogeneousMedium::useHierarchical(HierarchicalMajorants majorants) {
    hierarchical_ = std::move(majorants);
    const float toCells = 1.0f / float(hierarchical_.cellVoxels());
    cellLo_ = desc_.density.indexLo() * toCells;
    cellHi_ = desc_.density.indexHi() * toCells;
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
