// The walk-cost estimate that picks a sparse grid's majorant cells
// and a dense grid's majorant resolution (media/majorant_walk_cost.h): its segments and
// null collisions per line match an independent quadrature of their expectations along
// random lines of the same distribution (z-test), and it picks coarse cells for a thin
// medium and fine cells for a thick one.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/majorant_walk_cost.h"
#include "media/phase_function.h"
#include "media/sparse_grid.h"
#include "support/statistics.h"

namespace ears {
namespace {

// A smooth blob over an empty margin: bricks and blocks partly empty, densities up to 1.
DenseGrid blobDensity(int n) {
    std::vector<float> data(size_t(n) * n * n, 0.0f);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const float s = 1.0f / float(n);
                const Vec3 u((float(x) + 0.5f) * s - 0.45f, (float(y) + 0.5f) * s - 0.5f,
                             (float(z) + 0.5f) * s - 0.55f);
                const float r2 = dot(u, u);
                if (r2 < 0.12f) data[(size_t(z) * n + y) * n + x] = std::exp(-r2 / 0.03f);
            }
    return DenseGrid(n, n, n, 1, std::move(data));
}

std::shared_ptr<const SparseGrid> blobGrid(int n) {
    return std::make_shared<const SparseGrid>(SparseGrid::fromDense(blobDensity(n)));
}

const Transform kPlacement = Transform::scale(Vec3(2, 1.5f, 1));

HeterogeneousMedium blobMedium(GridField density, float scale, bool fixedCells) {
    HeterogeneousMediumDesc desc;
    desc.density = std::move(density);
    desc.scale = scale;
    desc.phase = std::make_shared<IsotropicPhase>();
    desc.fixedMajorantCells = fixedCells;
    return HeterogeneousMedium(std::move(desc));
}

HeterogeneousMedium blobMedium(const std::shared_ptr<const SparseGrid>& grid, float scale,
                               bool fixedCells = false) {
    return blobMedium(GridField(grid, kPlacement, SampleLayout::NodeCentred), scale, fixedCells);
}

HeterogeneousMedium denseBlobMedium(int n, float scale, bool fixedCells = false) {
    return blobMedium(GridField(std::make_shared<const DenseGrid>(blobDensity(n)), kPlacement,
                                SampleLayout::NodeCentred),
                      scale, fixedCells);
}

struct LineExpectation {
    double segments = 0, nullCollisions = 0;
};

// Along one line: a walk visits a segment when it reaches the segment's start (probability
// T there) and meets null collisions at rate sigma_maj - sigma_t while it goes on, so
// E[segments] = sum of T(segment start) and E[nulls] = integral of (sigma_maj - sigma_t) T,
// by the midpoint rule on 64 steps per segment.
LineExpectation quadrature(const HeterogeneousMedium& medium, const Ray& ray, float tMax) {
    LineExpectation e;
    MajorantIterator it = medium.majorants(ray, 0.0f, tMax);
    MajorantSegment seg;
    double opticalDepth = 0;
    while (it.next(seg)) {
        e.segments += std::exp(-opticalDepth);
        const int steps = 64;
        const double dt = (double(seg.tMax) - seg.tMin) / steps;
        for (int k = 0; k < steps; ++k) {
            const float t = float(seg.tMin + (k + 0.5) * dt);
            const double sigmaT = medium.at(ray.at(t)).sigmaT()[0];
            // T at the step's middle: half the step's own depth.
            const double T = std::exp(-(opticalDepth + 0.5 * sigmaT * dt));
            e.nullCollisions += (double(seg.sigmaMaj[0]) - sigmaT) * T * dt;
            opticalDepth += sigmaT * dt;
        }
    }
    return e;
}

TEST(MajorantWalkCost, MatchesTheExpectedSegmentsAndNullCollisionsOfItsLines) {
    const auto grid = blobGrid(48);
    const double level = test::sidakLevel(1e-3, 2.0 * 2 * 2 * 2);
    for (const float scale : {2.0f, 30.0f}) {
        for (const int variant : {0, 1, 2, 3}) {
            // Sparse with fixed or chosen cells, dense with fixed or chosen cells.
            const bool fixed = variant % 2 == 0;
            const HeterogeneousMedium medium =
                variant < 2 ? blobMedium(grid, scale, fixed) : denseBlobMedium(48, scale, fixed);
            // The estimate, over independent seeds: its mean and standard error.
            std::vector<double> segments, nulls;
            for (uint64_t seed = 0; seed < 16; ++seed) {
                const MajorantWalkCost c = estimateMajorantWalkCost(medium, 2000, seed);
                segments.push_back(c.segments);
                nulls.push_back(c.nullCollisions);
            }
            // The reference: the same line distribution, expectations by quadrature.
            const Bounds3 box = medium.bounds();
            const Vec3 extent = box.extent();
            const float reach = length(extent);
            Pcg32 rng(77, 5);
            std::vector<double> refSegments, refNulls;
            for (int i = 0; i < 4000; ++i) {
                const Vec3 u(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
                const Vec3 d = squareToUniformSphere(rng.next2D());
                const Ray ray{box.lo + extent * u - d * reach, d};
                const LineExpectation e = quadrature(medium, ray, 2.0f * reach);
                refSegments.push_back(e.segments);
                refNulls.push_back(e.nullCollisions);
            }
            const auto check = [&](const std::vector<double>& estimate,
                                   const std::vector<double>& reference, const char* what) {
                const test::MeanEstimate a = test::meanAndError(estimate);
                const test::MeanEstimate b = test::meanAndError(reference);
                const double se = std::hypot(a.standardError, b.standardError);
                EXPECT_GT(test::twoSidedNormalP((a.mean - b.mean) / se), level)
                    << what << ", scale " << scale << ", variant " << variant
                    << ", sparse cells of " << medium.hierarchicalMajorants().cellVoxels() << ": "
                    << a.mean << " against " << b.mean << " +- " << se;
            };
            check(segments, refSegments, "segments");
            check(nulls, refNulls, "null collisions");
        }
    }
}

TEST(MajorantWalkCost, ThinDenseGridsTakeCoarseCellsAndThickOnesFine) {
    // 48 voxels per axis: cells of 4, 8 or 16 voxels are 12, 6 or 3 per axis.
    EXPECT_EQ(denseBlobMedium(48, 0.05f).majorantGrid().res(0), 3);
    EXPECT_EQ(denseBlobMedium(48, 100.0f).majorantGrid().res(0), 12);
    EXPECT_EQ(denseBlobMedium(48, 0.05f, true).majorantGrid().res(0), 12);
}

TEST(MajorantWalkCost, ThinMediaTakeCoarseCellsAndThickMediaFineOnes) {
    const auto grid = blobGrid(48);
    // Optical depth about 0.05 across the blob: few null collisions either way, so the
    // cells that halve the segments win.
    EXPECT_EQ(blobMedium(grid, 0.05f).hierarchicalMajorants().cellVoxels(), 8);
    // Optical depth about 100: the tighter bounds of small cells save more than they cost.
    EXPECT_EQ(blobMedium(grid, 100.0f).hierarchicalMajorants().cellVoxels(), 4);
    // The memory rule alone keeps this small grid's fine cells.
    EXPECT_EQ(blobMedium(grid, 0.05f, true).hierarchicalMajorants().cellVoxels(), 4);
    // The choice is a function of the medium: the same estimate every time.
    const HeterogeneousMedium thin = blobMedium(grid, 0.05f);
    EXPECT_EQ(estimateMajorantWalkCost(thin, 500, 3).segments,
              estimateMajorantWalkCost(thin, 500, 3).segments);
}

// An extinction of 1e8 (a cloud scaled by mistake): each line's walk is cut at
// kMaxCollisionsPerLine collisions, so that building the medium, which runs the estimate
// for both cell sizes, takes moments rather than minutes.
TEST(MajorantWalkCost, AVeryDenseMediumCutsEachLinesWalk) {
    const HeterogeneousMedium dense = blobMedium(blobGrid(32), 1e8f);
    const MajorantWalkCost c = estimateMajorantWalkCost(dense, 200, 5);
    // No line walks further than the cut; with a path's work bound of 1e6 instead, some
    // line reaches it and the 200 lines take about 50 s.
    EXPECT_LE(c.mostCollisions, kMaxCollisionsPerLine);
    EXPECT_GT(c.mostCollisions, 100u);  // the medium is dense enough to test the cut
}

}  // namespace
}  // namespace ears
