// The brick-by-brick cloud (what `ears generate-cloud` writes) holds exactly the dense
// cloud's voxels, and the bricks it skips without evaluating the noise are truly empty.
#include <gtest/gtest.h>

#include "media/procedural_cloud.h"

namespace ears {
namespace {

TEST(ProceduralCloud, BricksMatchTheDenseCloudAndSkipOnlyEmptyBricks) {
    for (const int clouds : {1, 9}) {
        CloudParams params;
        params.resolution = clouds == 1 ? 40 : 128;
        params.clouds = clouds;
        const DenseGrid dense = makeCloudDensity(params);
        int res[3];
        cloudResolution(params, res);
        ASSERT_EQ(res[0], dense.nx());
        ASSERT_EQ(res[1], dense.ny());
        ASSERT_EQ(res[2], dense.nz());
        int skipped = 0, kept = 0;
        for (int bz = 0; bz * 8 < res[2]; ++bz)
            for (int by = 0; by * 8 < res[1]; ++by)
                for (int bx = 0; bx * 8 < res[0]; ++bx) {
                    float values[512];
                    std::fill(values, values + 512, -1.0f);
                    const bool any = makeCloudBrick(params, bx, by, bz, values);
                    (any ? kept : skipped) += 1;
                    for (int z = 0; z < 8; ++z)
                        for (int y = 0; y < 8; ++y)
                            for (int x = 0; x < 8; ++x) {
                                const int i = 8 * bx + x, j = 8 * by + y, k = 8 * bz + z;
                                if (i >= res[0] || j >= res[1] || k >= res[2]) continue;
                                const float truth = dense.voxel(i, j, k).r;
                                if (!any) {
                                    ASSERT_EQ(truth, 0.0f) << "skipped a non-empty brick";
                                } else {
                                    ASSERT_EQ(values[(z * 8 + y) * 8 + x], truth);
                                }
                            }
                }
        if (clouds > 1) {
            EXPECT_GT(skipped, kept) << "a cloudscape is sparse";
        }
        EXPECT_GT(kept, 0);
    }
}

}  // namespace
}  // namespace ears
