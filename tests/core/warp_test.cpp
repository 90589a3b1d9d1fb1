// Statistical tests of the square-to-domain warps: chi-square fit of sampled directions
// against the stated densities, integrated over (cos theta, phi) cells.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/rng.h"
#include "core/warp.h"
#include "support/statistics.h"

namespace ears {
namespace {

constexpr int kThetaCells = 10, kPhiCells = 20;
constexpr int kSamples = 200000;

// Cells uniform in z = cos(theta) and phi, so each has solid angle 2*2pi/(Nz*Nphi).
int cellOf(const Vec3& w) {
    const int iz = std::min(kThetaCells - 1, int((w.z + 1) * 0.5f * kThetaCells));
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += kTwoPi;
    const int ip = std::min(kPhiCells - 1, int(phi / kTwoPi * kPhiCells));
    return iz * kPhiCells + ip;
}

// Expected cell probabilities by midpoint quadrature of the pdf on a sub-grid.
std::vector<double> expectedCounts(const std::function<double(const Vec3&)>& pdf) {
    std::vector<double> e(kThetaCells * kPhiCells, 0.0);
    const int sub = 16;
    for (int iz = 0; iz < kThetaCells; ++iz)
        for (int ip = 0; ip < kPhiCells; ++ip) {
            double sum = 0;
            for (int a = 0; a < sub; ++a)
                for (int b = 0; b < sub; ++b) {
                    const double z = -1 + 2.0 * (iz + (a + 0.5) / sub) / kThetaCells;
                    const double phi = 2 * M_PI * (ip + (b + 0.5) / sub) / kPhiCells;
                    const double r = std::sqrt(std::max(0.0, 1 - z * z));
                    sum += pdf(Vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
                }
            const double cellSolidAngle = (2.0 / kThetaCells) * (2 * M_PI / kPhiCells);
            e[size_t(iz * kPhiCells + ip)] = sum / (sub * sub) * cellSolidAngle * kSamples;
        }
    return e;
}

void checkWarp(const std::function<Vec3(Vec2)>& warp, const std::function<double(const Vec3&)>& pdf,
               uint64_t seed) {
    Pcg32 rng(seed, 1);
    std::vector<double> observed(kThetaCells * kPhiCells, 0.0);
    for (int i = 0; i < kSamples; ++i) {
        const Vec3 w = warp(rng.next2D());
        ASSERT_NEAR(length(w), 1.0f, 1e-4f);
        observed[size_t(cellOf(w))] += 1;
    }
    const auto result = test::chiSquareTest(observed, expectedCounts(pdf));
    EXPECT_GT(result.pValue, 1e-4) << result.message;
}

TEST(Warp, CosineHemisphereFitsItsPdf) {
    checkWarp(
        squareToCosineHemisphere, [](const Vec3& w) { return cosineHemispherePdf(w); }, 7);
}

TEST(Warp, UniformSphereFitsItsPdf) {
    checkWarp(
        squareToUniformSphere, [](const Vec3&) { return double(uniformSpherePdf()); }, 8);
}

TEST(Warp, UniformHemisphereFitsItsPdf) {
    checkWarp(
        squareToUniformHemisphere, [](const Vec3& w) { return double(uniformHemispherePdf(w)); },
        9);
}

TEST(Warp, UniformConeFitsItsPdf) {
    const float cosMax = 0.3f;
    checkWarp([&](Vec2 u) { return squareToUniformCone(u, cosMax); },
              [&](const Vec3& w) { return w.z >= cosMax ? double(uniformConePdf(cosMax)) : 0.0; },
              10);
}

TEST(Warp, ChiSquareDetectsAWrongPdf) {
    // The test machinery must be able to fail: cosine samples against a uniform pdf.
    Pcg32 rng(11, 1);
    std::vector<double> observed(kThetaCells * kPhiCells, 0.0);
    for (int i = 0; i < kSamples; ++i)
        observed[size_t(cellOf(squareToCosineHemisphere(rng.next2D())))] += 1;
    const auto result = test::chiSquareTest(
        observed, expectedCounts([](const Vec3& w) { return double(uniformHemispherePdf(w)); }));
    EXPECT_LT(result.pValue, 1e-6);
}

TEST(Warp, TriangleSamplesAreUniform) {
    // Barycentrics uniform over the triangle: split it in 4 congruent sub-triangles.
    Pcg32 rng(12, 1);
    std::vector<double> observed(4, 0.0);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        const Vec2 b = squareToUniformTriangle(rng.next2D());
        ASSERT_GE(b.x, 0);
        ASSERT_GE(b.y, 0);
        ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
        int cell;
        if (b.x > 0.5f)
            cell = 0;
        else if (b.y > 0.5f)
            cell = 1;
        else if (b.x + b.y < 0.5f)
            cell = 2;
        else
            cell = 3;
        observed[size_t(cell)] += 1;
    }
    const auto result = test::chiSquareTest(observed, std::vector<double>(4, n / 4.0));
    EXPECT_GT(result.pValue, 1e-4) << result.message;
}

TEST(Warp, ConcentricDiskStaysInsideAndIsUniform) {
    Pcg32 rng(13, 1);
    const int n = 100000;
    std::vector<double> rings(5, 0.0);
    for (int i = 0; i < n; ++i) {
        const Vec2 d = squareToUniformDiskConcentric(rng.next2D());
        const float r2 = d.x * d.x + d.y * d.y;
        ASSERT_LE(r2, 1.0f + 1e-5f);
        rings[size_t(std::min(4, int(r2 * 5)))] += 1;  // equal-area rings
    }
    const auto result = test::chiSquareTest(rings, std::vector<double>(5, n / 5.0));
    EXPECT_GT(result.pValue, 1e-4) << result.message;
}

}  // namespace
}  // namespace ears
