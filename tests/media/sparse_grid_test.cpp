// The sparse brick grid gives the dense grid's values bit for bit; its hierarchical
// majorants bound every lookup along every ray (brute force), cover the ray with contiguous
// segments, are no looser than the one-voxel slack says, and cross empty space in one
// segment per run of empty blocks. Transmittance through a sparse medium is unbiased.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/hierarchical_majorants.h"
#include "media/reference_tracking.h"
#include "media/sparse_grid.h"
#include "media_test_util.h"

namespace ears {
namespace {

// Blobs of random values over zero background, placed so that bricks are partly filled,
// whole bricks and blocks are empty, and data touches brick faces and the grid's edges.
DenseGrid blobGrid(Pcg32& rng, int nx, int ny, int nz) {
    std::vector<float> data(size_t(nx) * ny * nz, 0.0f);
    const Vec3 centres[] = {Vec3(0.2f, 0.3f, 0.25f), Vec3(0.75f, 0.6f, 0.5f), Vec3(1, 1, 0)};
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
                const Vec3 u(float(x) / float(nx), float(y) / float(ny), float(z) / float(nz));
                for (const Vec3& c : centres)
                    if (length(u - c) < 0.18f && rng.nextFloat() < 0.8f)
                        data[(size_t(z) * ny + y) * nx + x] = 0.1f + 5.0f * rng.nextFloat();
            }
    return DenseGrid(nx, ny, nz, 1, std::move(data));
}

TEST(SparseGrid, MatchesTheDenseGridBitForBit) {
    Pcg32 rng(3, 1);
    const DenseGrid dense = blobGrid(rng, 37, 29, 45);
    const SparseGrid sparse = SparseGrid::fromDense(dense);
    size_t nonZero = 0;
    for (int z = 0; z < 45; ++z)
        for (int y = 0; y < 29; ++y)
            for (int x = 0; x < 37; ++x) {
                ASSERT_EQ(sparse.voxel(x, y, z), dense.voxel(x, y, z).r)
                    << x << " " << y << " " << z;
                nonZero += dense.voxel(x, y, z).r != 0.0f;
            }
    EXPECT_EQ(sparse.nonZeroVoxels(), nonZero);
    EXPECT_EQ(sparse.maxValue(), dense.maxValue().r);
    for (int i = 0; i < 200000; ++i) {
        // Continuous points beyond the edges too (both clamp), and on brick faces.
        Vec3 p(rng.nextFloat() * 39 - 1, rng.nextFloat() * 31 - 1, rng.nextFloat() * 47 - 1);
        if (i % 4 == 0) p[i % 3] = float(8 * (i % 5));
        ASSERT_EQ(sparse.lookup(p), dense.lookup(p).r) << p.x << " " << p.y << " " << p.z;
        ASSERT_EQ(sparse.lookupNearest(p), dense.lookupNearest(p).r);
    }
}

TEST(SparseGrid, MemoryFollowsTheOccupiedBricks) {
    // One 10^3 blob in a 1000^3 box: dense storage would take 4 GB.
    std::vector<SparseGrid::BrickCoord> bricks;
    for (int z = 60; z < 62; ++z)
        for (int y = 60; y < 62; ++y)
            for (int x = 60; x < 62; ++x) bricks.push_back({x, y, z});
    const SparseGrid grid(1000, 1000, 1000, bricks, [](const SparseGrid::BrickCoord& b, float* v) {
        for (int i = 0; i < 512; ++i) v[i] = float(b.x + i % 8);
    });
    EXPECT_EQ(grid.nonZeroVoxels(), 8u * 512u);
    EXPECT_LT(grid.memoryBytes(), size_t(1) << 20);
    EXPECT_EQ(grid.voxel(60 * 8 + 3, 60 * 8, 61 * 8), 63.0f);
    EXPECT_EQ(grid.voxel(10, 10, 10), 0.0f);
    const HierarchicalMajorants majorants(grid);
    EXPECT_LT(majorants.memoryBytes(), size_t(1) << 20);
    EXPECT_EQ(majorants.blockMax(0, 0, 0), 0.0f);
    EXPECT_EQ(majorants.blockMax(3, 3, 3), 61.0f + 7.0f);
}

// Two bricks 22,000 voxels apart: 5.1 million blocks, nearly all empty, which the majorants
// skip unscanned (scanning each block brick by brick took minutes before the render
// started). The blocks at both ends, and the one across a block edge from a brick (its
// one voxel of slack), still get their bounds.
TEST(HierarchicalMajorants, AVastEmptyGridIsBuiltWithoutScanningItsEmptyBlocks) {
    const int n = 22000, last = n / 8 - 1;  // bricks per axis: 2750
    const SparseGrid grid(n, n, n, {{0, 0, 0}, {last, last, last}, {15, 0, 0}},
                          [](const SparseGrid::BrickCoord& b, float* v) {
                              for (int i = 0; i < 512; ++i) v[i] = 1.0f + float(b.x > 0);
                          });
    const HierarchicalMajorants majorants(grid);
    const int end = majorants.blocks(0) - 1;
    ASSERT_EQ(end, (n + 127) / 128 - 1);
    EXPECT_EQ(majorants.blockMax(0, 0, 0), 2.0f);  // brick 15 is the block's last
    EXPECT_EQ(majorants.blockMax(end, end, end), 2.0f);
    EXPECT_EQ(majorants.blockMax(end / 2, end / 2, end / 2), 0.0f);
    // Block 1's slack voxel reaches brick 15's last voxel column: not zero.
    EXPECT_GT(majorants.blockMax(1, 0, 0), 0.0f);
    EXPECT_EQ(majorants.blockMax(2, 0, 0), 0.0f);
}

// A cell's maximum is exactly the one over the voxels [s c, s c + s] its trilinear lookups
// read, maximum plus excess the one over [s c - 1, s c + s + 1] (one voxel of slack for
// rounding), and its minimum the one over the latter, for cells of s = 4 and 8 voxels;
// block bounds are the extrema of their cells'.
TEST(HierarchicalMajorants, BoundsAreTheSupportAndSlackRegionsExtrema) {
    Pcg32 rng(5, 2);
    const DenseGrid dense = blobGrid(rng, 150, 40, 70);
    const SparseGrid sparse = SparseGrid::fromDense(dense);
    const int res[3] = {150, 40, 70};
    for (const int cellLog2 : {2, 3}) {
        const HierarchicalMajorants m(sparse, cellLog2);
        const int s = m.cellVoxels(), perBlock = m.blockCells();
        ASSERT_EQ(s * perBlock, 128);
        int tighter = 0;
        for (int cz = 0; cz < m.cells(2); ++cz)
            for (int cy = 0; cy < m.cells(1); ++cy)
                for (int cx = 0; cx < m.cells(0); ++cx) {
                    const int c[3] = {cx, cy, cz};
                    const auto extrema = [&](int slack, float& mx, float& mn) {
                        int lo[3], hi[3];
                        for (int a = 0; a < 3; ++a) {
                            lo[a] = std::clamp(s * c[a] - slack, 0, res[a] - 1);
                            hi[a] = std::clamp(s * c[a] + s + slack, 0, res[a] - 1);
                        }
                        mx = 0, mn = kInfinity;
                        for (int z = lo[2]; z <= hi[2]; ++z)
                            for (int y = lo[1]; y <= hi[1]; ++y)
                                for (int x = lo[0]; x <= hi[0]; ++x) {
                                    mx = std::max(mx, dense.voxel(x, y, z).r);
                                    mn = std::min(mn, dense.voxel(x, y, z).r);
                                }
                    };
                    float mxSupport, mnSupport, mx, mn;
                    extrema(0, mxSupport, mnSupport);
                    extrema(1, mx, mn);
                    ASSERT_EQ(m.cellMax(cx, cy, cz), mxSupport)
                        << s << ": " << cx << " " << cy << " " << cz;
                    ASSERT_GE(m.cellMax(cx, cy, cz) + m.cellMaxExcess(cx, cy, cz), mx)
                        << s << ": " << cx << " " << cy << " " << cz;
                    ASSERT_LE(m.cellMax(cx, cy, cz) + m.cellMaxExcess(cx, cy, cz), mx * (1 + 1e-6f))
                        << s << ": " << cx << " " << cy << " " << cz;
                    ASSERT_EQ(m.cellMin(cx, cy, cz), mn)
                        << s << ": " << cx << " " << cy << " " << cz;
                    tighter += mxSupport < mx;
                    ASSERT_LE(m.cellMax(cx, cy, cz) + m.cellMaxExcess(cx, cy, cz),
                              m.blockMax(cx / perBlock, cy / perBlock, cz / perBlock));
                    ASSERT_GE(m.cellMin(cx, cy, cz),
                              m.blockMin(cx / perBlock, cy / perBlock, cz / perBlock));
                }
        // The blobs vary within a voxel's reach: the support is tighter in many cells.
        EXPECT_GT(tighter, 0) << s;
    }
    // Small grids get the finer cells.
    EXPECT_EQ(HierarchicalMajorants(sparse).cellVoxels(), 4);
}

HeterogeneousMedium sparseMedium(const std::shared_ptr<const SparseGrid>& grid,
                                 const Transform& unitToWorld, float scale) {
    HeterogeneousMediumDesc desc;
    desc.density = GridField(grid, unitToWorld, SampleLayout::NodeCentred);
    desc.scale = scale;
    desc.albedo = GridField::constant(Rgb(0.6f));
    desc.phase = std::make_shared<IsotropicPhase>();
    return HeterogeneousMedium(std::move(desc));
}

// A walk adds to a cell's maximum only the share of the next voxels' excess that its
// rounding can reach: a spike one voxel past a cell leaves that cell's majorant near the
// cell's own values for a ray in an ordinary scene, and only a whole voxel of slack (the
// default IndexRounding, as pbrt-v4 bounds) takes the spike in.
TEST(HierarchicalMajorants, ASpikeBeyondTheSupportBarelyRaisesTheMajorant) {
    const int n = 32;
    std::vector<float> data(size_t(n) * n * n, 1.0f);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y) data[(size_t(z) * n + y) * n + 9] = 100.0f;
    const SparseGrid grid = SparseGrid::fromDense(DenseGrid(n, n, n, 1, std::move(data)));
    const HierarchicalMajorants m(grid, 2);
    ASSERT_EQ(m.cellMax(1, 3, 3), 1.0f);  // voxels 4..8
    ASSERT_EQ(m.cellMaxExcess(1, 3, 3), 99.0f);
    // Unit cube to world: 2 units wide, 15.5 voxels per unit (node-centred).
    const float scale = 2.0f;
    HeterogeneousMediumDesc desc;
    desc.density = GridField(std::make_shared<const SparseGrid>(grid), Transform::scale(Vec3(2.0f)),
                             SampleLayout::NodeCentred);
    desc.scale = scale;
    desc.phase = std::make_shared<IsotropicPhase>();
    const HeterogeneousMedium medium(std::move(desc));
    // Along x at voxel y = z = 13.5: cell 1 spans x in [4, 8) voxels = [0.258, 0.516) world.
    const float voxel = 2.0f / float(n - 1);
    const Ray ray{Vec3(-0.5f, 13.5f * voxel, 13.5f * voxel), Vec3(1, 0, 0)};
    const auto majorantAt = [&](float x, const IndexRounding* rounding) {
        Vec3 o, d;
        medium.desc().density.worldToIndexRay(ray.o, ray.d, o, d);
        MajorantIterator it =
            rounding ? MajorantIterator::hierarchical(m, o * 0.25f, d * 0.25f, Vec3(0.0f),
                                                      Vec3(float(n - 1) / 4), 0.0f, 10.0f,
                                                      Rgb(scale), *rounding)
                     : medium.majorants(ray, 0.0f, 10.0f);
        MajorantSegment seg;
        while (it.next(seg))
            if (seg.tMin <= x + 0.5f && x + 0.5f < seg.tMax) return seg.sigmaMaj.r;
        return -1.0f;
    };
    const float cellMiddle = 6.0f * voxel;
    const float tight = majorantAt(cellMiddle, nullptr);
    EXPECT_GE(tight, scale * 1.0f);
    EXPECT_LT(tight, scale * 2.0f) << "the rounding bound of an ordinary ray is far below a voxel";
    const IndexRounding wholeVoxel;
    EXPECT_EQ(majorantAt(cellMiddle, &wholeVoxel), scale * 100.0f);
}

TEST(HierarchicalMajorants, BoundEveryLookupAndCoverTheRay) {
    Pcg32 rng(9, 4);
    const auto grid =
        std::make_shared<const SparseGrid>(SparseGrid::fromDense(blobGrid(rng, 300, 90, 140)));
    // A rotated, non-uniformly scaled placement.
    // A rotated, non-uniformly scaled placement; near the origin and far from it (where
    // rounding errors reach a good part of a voxel and the slack must grow with them).
    for (const Vec3& offset : {Vec3(0.5f, -1, 2), Vec3(3000.5f, -2000, 1000)}) {
        const Transform place = Transform::translate(offset) *
                                Transform::rotate(Vec3(1, 2, 3), 30.0f) *
                                Transform::scale(Vec3(3, 1, 1.5f));
        const HeterogeneousMedium medium = sparseMedium(grid, place, 2.0f);
        const Bounds3 box = medium.bounds();
        int zeroSegments = 0;
        for (int r = 0; r < 4000; ++r) {
            const Ray ray = test::rayAroundBox(box, r, rng);
            const float tMax = 3.0f * length(box.extent());
            MajorantIterator it = medium.majorants(ray, 0.0f, tMax);
            MajorantSegment seg;
            float prevEnd = -1, first = -1;
            while (it.next(seg)) {
                ASSERT_LE(seg.tMin, seg.tMax);
                if (prevEnd >= 0) {
                    ASSERT_EQ(seg.tMin, prevEnd) << "segments not contiguous";
                }
                if (first < 0) first = seg.tMin;
                prevEnd = seg.tMax;
                zeroSegments += seg.sigmaMaj.isBlack();
                for (int k = 0; k < 6; ++k) {
                    const float t =
                        seg.tMin + (seg.tMax - seg.tMin) * (k < 2 ? float(k) : rng.nextFloat());
                    const float s = medium.at(ray.at(t)).sigmaT().r;
                    ASSERT_LE(s, seg.sigmaMaj.r * (1 + 1e-5f) + 1e-6f) << "ray " << r << " t " << t;
                    ASSERT_GE(s, seg.sigmaMin.r * (1 - 1e-5f) - 1e-6f) << "ray " << r << " t " << t;
                }
            }
            // Every non-zero lookup on the ray lies inside the covered interval.
            for (int k = 0; k < 64; ++k) {
                const float t = tMax * (float(k) + rng.nextFloat()) / 64;
                if (medium.at(ray.at(t)).sigmaT().r > 0) {
                    ASSERT_GE(t, first) << "ray " << r;
                    ASSERT_LE(t, prevEnd) << "ray " << r;
                }
            }
        }
        EXPECT_GT(zeroSegments, 0);
    }
}

TEST(HierarchicalMajorants, EmptyBlocksCostOneSegmentPerRun) {
    // Data in one brick at the corner of a 2048 x 512 x 512 box (16 x 4 x 4 blocks).
    const auto grid = std::make_shared<const SparseGrid>(
        2048, 512, 512, std::vector<SparseGrid::BrickCoord>{{0, 0, 0}},
        [](const SparseGrid::BrickCoord&, float* v) { std::fill(v, v + 512, 1.0f); });
    const HeterogeneousMedium medium =
        sparseMedium(grid, Transform::scale(Vec3(2047, 511, 511)), 1);
    // Along x at the far side of the box: 16 empty blocks, one segment.
    const auto count = [&](const Ray& ray) {
        MajorantIterator it = medium.majorants(ray, 0.0f, 1e5f);
        MajorantSegment seg;
        int n = 0;
        while (it.next(seg)) ++n;
        return n;
    };
    EXPECT_EQ(count(Ray{Vec3(-1, 300, 300), Vec3(1, 0, 0)}), 1);
    EXPECT_EQ(count(Ray{Vec3(-1, 300, 300), normalize(Vec3(1, 0.1f, -0.05f))}), 1);
    // Through the occupied corner: the corner block's cells, then one empty run.
    const int corner = count(Ray{Vec3(-1, 4, 4), Vec3(1, 0, 0)});
    EXPECT_GE(corner, 3);
    EXPECT_LE(corner, medium.hierarchicalMajorants().blockCells() + 1);
}

TEST(SparseGrid, TransmittanceEstimatorsAreUnbiasedThroughASparseMedium) {
    Pcg32 rng(21, 6);
    const auto grid =
        std::make_shared<const SparseGrid>(SparseGrid::fromDense(blobGrid(rng, 80, 60, 70)));
    const HeterogeneousMedium medium = sparseMedium(
        grid, Transform::translate(Vec3(-1, -1, -1)) * Transform::scale(Vec3(2)), 0.4f);
    for (int r = 0; r < 3; ++r) {
        const Vec3 d = squareToUniformSphere(rng.next2D());
        // Through the second blob, centred at world (0.5, 0.2, 0).
        const Ray ray{Vec3(0.5f + 0.05f * float(r), 0.2f, -0.05f * float(r)) - d * 2.0f, d};
        const float tMax = 4.0f;
        const int steps = 40000;
        double tau = 0;
        for (int i = 0; i < steps; ++i)
            tau += medium.at(ray.at((float(i) + 0.5f) * tMax / float(steps))).sigmaT().r;
        tau *= double(tMax) / steps;
        ASSERT_GT(tau, 0.1);
        const double truth = std::exp(-tau);
        std::vector<double> ratio, residual, delta;
        TrackingWork work;
        for (int i = 0; i < 20000; ++i) {
            ratio.push_back(ratioTrackingTransmittance(medium, ray, 0, tMax, rng, work).r);
            residual.push_back(residualRatioTransmittance(medium, ray, 0, tMax, rng, work).r);
            delta.push_back(deltaTrack(medium, ray, 0, tMax, 0, rng, work).collided ? 0.0 : 1.0);
        }
        test::expectUnbiased(ratio, truth, "ratio tracking");
        test::expectUnbiased(residual, truth, "residual ratio tracking");
        test::expectUnbiased(delta, truth, "delta tracking");
        EXPECT_FALSE(work.limitHit);
    }
}

}  // namespace
}  // namespace ears
