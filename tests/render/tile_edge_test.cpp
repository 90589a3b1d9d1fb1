// The render loop's tile size: large tiles where the image has enough of them for the
// workers, smaller ones (not below 8 pixels) where it has not.
#include <gtest/gtest.h>

#include "render/render_loop.h"

namespace ears {
namespace {

int tileCount(int width, int height, int edge) {
    return ((width + edge - 1) / edge) * ((height + edge - 1) / edge);
}

TEST(TileEdge, KeepsTheLargestEdgeWhenEveryWorkerHasFourTiles) {
    EXPECT_EQ(tileEdgeFor(128, 128, 32, 2), 32);  // 16 tiles for 2 workers
    EXPECT_EQ(tileEdgeFor(128, 128, 32, 4), 32);  // exactly 4 per worker
    EXPECT_EQ(tileEdgeFor(1920, 1080, 32, 64), 32);
}

TEST(TileEdge, HalvesTheEdgeUntilTheWorkersHaveEnoughTiles) {
    // 128 x 128 on 16 threads: 16 tiles of 32, 64 of 16.
    EXPECT_EQ(tileEdgeFor(128, 128, 32, 16), 16);
    // On 100 threads even 8-pixel tiles (256) are fewer than 4 per worker: 8 is the floor.
    EXPECT_EQ(tileEdgeFor(128, 128, 32, 100), 8);
    // Partial tiles at the edges count as tiles.
    const int edge = tileEdgeFor(150, 100, 32, 5);
    EXPECT_EQ(edge, 32);  // 5 x 4 = 20 tiles
    EXPECT_GE(tileCount(150, 100, edge), 20);
}

TEST(TileEdge, EveryChoiceCoversTheImageAndStaysWithinItsBounds) {
    for (int workers : {1, 2, 3, 7, 16, 100, 4096})
        for (int width : {1, 7, 40, 128, 333, 1024})
            for (int height : {1, 9, 30, 128, 517}) {
                const int edge = tileEdgeFor(width, height, 32, workers);
                EXPECT_GE(edge, 8);
                EXPECT_LE(edge, 32);
                // Either the workers have 4 tiles each or the edge is at its floor.
                EXPECT_TRUE(tileCount(width, height, edge) >= 4 * workers || edge == 8)
                    << width << "x" << height << " on " << workers;
                // Halving never went further than needed.
                if (edge < 32) {
                    EXPECT_LT(tileCount(width, height, 2 * edge), 4 * workers);
                }
            }
}

TEST(TileEdge, ARequestedEdgeBelowTheFloorIsKeptAndTinyOnesAreRaisedToFour) {
    EXPECT_EQ(tileEdgeFor(128, 128, 4, 64), 4);
    EXPECT_EQ(tileEdgeFor(128, 128, 1, 1), 4);
    EXPECT_EQ(tileEdgeFor(128, 128, 0, 0), 4);
}

}  // namespace
}  // namespace ears
