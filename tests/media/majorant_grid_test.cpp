// The majorant grid bounds every trilinear lookup along every ray (brute force), and the
// DDA covers exactly the part of a ray inside the grid with contiguous segments.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "media/heterogeneous_medium.h"
#include "media/majorant_grid.h"
#include "media/phase_function.h"
#include "media_test_util.h"

namespace ears {
namespace {

std::shared_ptr<const DenseGrid> randomGrid(Pcg32& rng, int nx, int ny, int nz, int channels) {
    std::vector<float> data;
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                for (int c = 0; c < channels; ++c) {
                    // Sparse spikes over zero background, like smoke; the upper half in x
                    // is empty so that some majorant cells must be exactly zero.
                    const float u = rng.nextFloat();
                    const bool empty = u < 0.7f || x >= nx / 2;
                    data.push_back(empty ? 0.0f : 10.0f * rng.nextFloat() * float(c + 1));
                }
    return std::make_shared<DenseGrid>(nx, ny, nz, channels, std::move(data));
}

void checkBounds(const HeterogeneousMedium& medium, const Bounds3& box, Pcg32& rng,
                 const std::string& what) {
    int segmentsWithZero = 0, checked = 0;
    for (int r = 0; r < 3000; ++r) {
        // Rays from around the box in random directions, including axis-parallel ones.
        const Ray ray = test::rayAroundBox(box, r, rng);
        const float tMax = 3.0f * length(box.extent());
        MajorantIterator it = medium.majorants(ray, 0.0f, tMax);
        MajorantSegment seg;
        float prevEnd = -1;
        float covered = 0;
        while (it.next(seg)) {
            ASSERT_LE(seg.tMin, seg.tMax) << what;
            if (prevEnd >= 0) {
                ASSERT_EQ(seg.tMin, prevEnd) << what << ": segments not contiguous";
            }
            prevEnd = seg.tMax;
            covered += seg.tMax - seg.tMin;
            if (seg.sigmaMaj.isBlack()) ++segmentsWithZero;
            for (int k = 0; k < 8; ++k) {
                // The segment's ends too: where rounding can put a lookup in the next cell.
                const float t = k == 0   ? seg.tMin
                                : k == 1 ? seg.tMax
                                         : seg.tMin + (seg.tMax - seg.tMin) * rng.nextFloat();
                const Rgb s = medium.at(ray.at(t)).sigmaT();
                for (int c = 0; c < 3; ++c) {
                    ASSERT_LE(s[c], seg.sigmaMaj[c] * (1 + 1e-5f) + 1e-6f)
                        << what << ": majorant violated at t = " << t;
                    ASSERT_GE(s[c], seg.sigmaMin[c] * (1 - 1e-5f) - 1e-6f)
                        << what << ": minorant violated at t = " << t;
                }
                ++checked;
            }
        }
        // Brute force: outside the segments the density is zero.
        for (int k = 0; k < 16; ++k) {
            const float t = tMax * rng.nextFloat();
            bool inside = false;
            MajorantIterator again = medium.majorants(ray, 0.0f, tMax);
            while (again.next(seg)) inside |= (t >= seg.tMin && t <= seg.tMax);
            if (!inside) {
                const Vec3 p = ray.at(t);
                // Points within float rounding of the grid's faces are not conclusive.
                const Vec3 u = medium.desc().density.worldToUnit().applyPoint(p);
                const float margin = 1e-4f;
                if (u.x > -margin && u.x < 1 + margin && u.y > -margin && u.y < 1 + margin &&
                    u.z > -margin && u.z < 1 + margin)
                    continue;
                ASSERT_TRUE(medium.at(p).sigmaT().isBlack()) << what << ": density outside";
            }
        }
    }
    EXPECT_GT(checked, 10000) << what;
    EXPECT_GT(segmentsWithZero, 0) << what << ": empty cells should have majorant 0";
}

TEST(MajorantGrid, BoundsEveryTrilinearLookup) {
    Pcg32 rng(21, 3);
    for (int channels : {1, 3})
        for (SampleLayout layout : {SampleLayout::NodeCentred, SampleLayout::CellCentred})
            for (int res : {0, 3, 16})
                for (const Vec3& offset : {Vec3(-1, 2, 0.5f), Vec3(2000, -1500, 800)}) {
                    const auto grid = randomGrid(rng, 26, 7, 22, channels);
                    // Rotated, non-uniformly scaled and translated placement, near the origin
                    // and far from it (larger rounding errors, which the slack must follow).
                    const Transform unitToWorld = Transform::translate(offset) *
                                                  Transform::rotate(Vec3(1, 1, 0), 35.0f) *
                                                  Transform::scale(Vec3(2.0f, 0.7f, 3.0f));
                    HeterogeneousMediumDesc desc;
                    desc.density = GridField(grid, unitToWorld, layout);
                    desc.scale = 1.7f;
                    desc.phase = std::make_shared<IsotropicPhase>();
                    desc.majorantResolution = res;
                    const HeterogeneousMedium medium(std::move(desc));
                    checkBounds(medium, medium.bounds(), rng,
                                "channels " + std::to_string(channels) + " layout " +
                                    std::to_string(int(layout)) + " res " + std::to_string(res) +
                                    " offset x " + std::to_string(offset.x));
                }
}

TEST(MajorantGrid, SegmentsCoverTheClippedRay) {
    Pcg32 rng(22, 3);
    const auto grid = randomGrid(rng, 8, 8, 8, 1);
    HeterogeneousMediumDesc desc;
    desc.density = GridField(grid, Transform::scale(Vec3(4.0f)), SampleLayout::NodeCentred);
    desc.phase = std::make_shared<IsotropicPhase>();
    desc.majorantResolution = 4;
    const HeterogeneousMedium medium(std::move(desc));
    // Straight through along x at the centre: enters at 1, leaves at 5, four cells.
    const Ray ray{Vec3(-1, 2.1f, 2.1f), Vec3(1, 0, 0)};
    MajorantIterator it = medium.majorants(ray, 0.0f, 10.0f);
    MajorantSegment seg;
    std::vector<MajorantSegment> segs;
    while (it.next(seg)) segs.push_back(seg);
    ASSERT_EQ(segs.size(), 4u);
    EXPECT_NEAR(segs.front().tMin, 1.0f, 1e-5f);
    EXPECT_NEAR(segs.back().tMax, 5.0f, 1e-5f);
    // Clipped by tMax inside the grid.
    it = medium.majorants(ray, 2.5f, 3.5f);
    segs.clear();
    while (it.next(seg)) segs.push_back(seg);
    ASSERT_EQ(segs.size(), 2u);
    EXPECT_FLOAT_EQ(segs.front().tMin, 2.5f);
    EXPECT_FLOAT_EQ(segs.back().tMax, 3.5f);
    // A ray that misses the grid yields nothing.
    it = medium.majorants(Ray{Vec3(-1, 5, 2), Vec3(1, 0, 0)}, 0.0f, 10.0f);
    EXPECT_FALSE(it.next(seg));
}

}  // namespace
}  // namespace ears
