// The separating-axis triangle-box test against brute force: a dense grid of points on
// the triangle. A grid point inside the box proves an overlap; an overlap the test reports
// must have a grid point within one grid spacing of the box.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/rng.h"
#include "core/triangle_box_overlap.h"

namespace ears {
namespace {

constexpr int kGrid = 64;  // grid points per triangle edge

// Whether some grid point of the triangle lies in `box` grown by `margin` on every side.
bool gridPointInBox(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box, float margin) {
    Bounds3 grown = box;
    grown.lo = grown.lo - Vec3(margin);
    grown.hi = grown.hi + Vec3(margin);
    for (int i = 0; i <= kGrid; ++i)
        for (int j = 0; i + j <= kGrid; ++j) {
            const float u = float(i) / kGrid, v = float(j) / kGrid;
            if (grown.contains(a * (1 - u - v) + b * u + c * v)) return true;
        }
    return false;
}

Vec3 randomPoint(Pcg32& rng, float range) {
    return Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * (2 * range) - Vec3(range);
}

TEST(TriangleBoxOverlap, AgreesWithADenseGridOfPointsOnRandomTriangles) {
    Pcg32 rng(17, 3);
    int overlaps = 0, separateWithBoundsOverlap = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        Bounds3 box;
        box.expand(randomPoint(rng, 1.0f));
        box.expand(randomPoint(rng, 1.0f));
        // Triangles of every size around the box: small ones near it, large ones across it.
        const float range = trial % 2 ? 1.5f : 3.0f;
        const Vec3 a = randomPoint(rng, range), b = randomPoint(rng, range),
                   c = randomPoint(rng, range);
        const bool overlap = triangleOverlapsBox(a, b, c, box);
        const float longest = std::max({length(b - a), length(c - b), length(a - c)});
        if (gridPointInBox(a, b, c, box, 0.0f)) {
            EXPECT_TRUE(overlap) << "trial " << trial << ": a grid point lies in the box";
        }
        if (overlap) {
            ++overlaps;
            EXPECT_TRUE(gridPointInBox(a, b, c, box, 2.0f * longest / kGrid))
                << "trial " << trial << ": reported overlap, but no point of the triangle is near";
        } else {
            Bounds3 tb;
            tb.expand(a);
            tb.expand(b);
            tb.expand(c);
            bool boundsOverlap = true;
            for (int axis = 0; axis < 3; ++axis)
                boundsOverlap =
                    boundsOverlap && tb.lo[axis] <= box.hi[axis] && tb.hi[axis] >= box.lo[axis];
            separateWithBoundsOverlap += boundsOverlap;
        }
    }
    // Both outcomes occur often, including separations that only the triangle's normal or
    // the edge axes find (the bounding boxes overlap).
    EXPECT_GT(overlaps, 400);
    EXPECT_GT(separateWithBoundsOverlap, 400);
}

TEST(TriangleBoxOverlap, TouchingCountsAndAGapDoesNot) {
    const Bounds3 box{Vec3(0.0f), Vec3(1.0f)};
    // A triangle in the plane z = 1 over the box's top face touches it.
    EXPECT_TRUE(
        triangleOverlapsBox(Vec3(0.2f, 0.2f, 1), Vec3(0.8f, 0.2f, 1), Vec3(0.5f, 0.8f, 1), box));
    EXPECT_FALSE(triangleOverlapsBox(Vec3(0.2f, 0.2f, 1.01f), Vec3(0.8f, 0.2f, 1.01f),
                                     Vec3(0.5f, 0.8f, 1.01f), box));
    // A large triangle slicing through the middle with every vertex outside the box.
    EXPECT_TRUE(triangleOverlapsBox(Vec3(-5, -5, 0.5f), Vec3(5, -5, 0.5f), Vec3(0, 10, 0.5f), box));
    // Beyond an edge of the box, in the plane x + y = 2.2 (the box reaches x + y = 2): only
    // the triangle's normal separates them, the face axes do not (the bounds overlap).
    EXPECT_FALSE(
        triangleOverlapsBox(Vec3(2.2f, 0, -1), Vec3(0, 2.2f, -1), Vec3(1.1f, 1.1f, 3), box));
}

TEST(TriangleBoxOverlap, FacePlaneWithinTheTolerance) {
    const Bounds3 box{Vec3(-1.0f), Vec3(1.0f)};
    const float tol = 1e-5f;
    EXPECT_TRUE(triangleInBoxFacePlane(Vec3(-1, -1, 1 + 0.5f * tol), Vec3(1, -1, 1),
                                       Vec3(1, 1, 1 - 0.5f * tol), box, tol));
    EXPECT_TRUE(
        triangleInBoxFacePlane(Vec3(-1, -3, -1), Vec3(-1, 3, -1), Vec3(-1, 0, 2), box, tol));
    EXPECT_FALSE(
        triangleInBoxFacePlane(Vec3(-1, -1, 1 + 2 * tol), Vec3(1, -1, 1), Vec3(1, 1, 1), box, tol));
    // Two vertices in the plane, the third inside the box: it cuts the box.
    EXPECT_FALSE(triangleInBoxFacePlane(Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(0, 0, 0), box, tol));
    // The vertices on different faces.
    EXPECT_FALSE(triangleInBoxFacePlane(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), box, tol));
}

TEST(TriangleBoxOverlap, FaceHoldingTheTriangle) {
    const Bounds3 box{Vec3(-1.0f, 0.0f, -2.0f), Vec3(1.0f, 1.0f, 2.0f)};
    const float tol = 1e-5f;
    // Each face, numbered 2 * axis (+1 for the high side), within the tolerance.
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(-1, 0, 0), Vec3(-1, 1, 0), Vec3(-1, 0.5f, 2), box, tol),
              0);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(1, 0, -2), Vec3(1 + 0.5f * tol, 1, 2), Vec3(1, 1, -2),
                                     box, tol),
              1);
    EXPECT_EQ(
        boxFaceHoldingTriangle(Vec3(-1, 0, -2), Vec3(1, 0, 2), Vec3(1, -0.5f * tol, -2), box, tol),
        2);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 1, 0), Vec3(0.5f, 1, 0), Vec3(0, 1, 0.5f), box, tol),
              3);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 0, -2), Vec3(1, 0, -2), Vec3(0, 1, -2), box, tol), 4);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 0, 2), Vec3(1, 1, 2), Vec3(-1, 1, 2), box, tol), 5);
    // In a face's plane but reaching past its edges, off the plane, or inside the box.
    EXPECT_EQ(
        boxFaceHoldingTriangle(Vec3(0, 1, 0), Vec3(1 + 2 * tol, 1, 0), Vec3(0, 1, 1), box, tol),
        -1);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 1, 0), Vec3(0.5f, 1, 0), Vec3(0, 1, -2.5f), box, tol),
              -1);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 1 + 2 * tol, 0), Vec3(0.5f, 1, 0), Vec3(0, 1, 0.5f),
                                     box, tol),
              -1);
    EXPECT_EQ(boxFaceHoldingTriangle(Vec3(0, 0.5f, 0), Vec3(0.5f, 0.5f, 0), Vec3(0, 0.5f, 0.5f),
                                     box, tol),
              -1);
}

}  // namespace
}  // namespace ears
