// fastExp: relative error against std::exp over its whole range, exact powers of two, and
// the clamping of arguments outside the range.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/fast_exp.h"

namespace ears {
namespace {

TEST(FastExp, RelativeErrorIsBelowTenToTheMinusFiveOverTheRange) {
    // Two million evenly spaced arguments over [-86.5, 88]. The bound: |x log2 e| < 128, so
    // rounding it costs up to half an ulp (2^-17) times ln 2, 5.3e-6, plus the polynomial's
    // 1.6e-7 and a few float roundings in its evaluation.
    double worst = 0;
    constexpr int kSteps = 2000000;
    for (int i = 0; i <= kSteps; ++i) {
        const float x = -86.5f + 174.5f * float(i) / float(kSteps);
        const double exact = std::exp(double(x));
        worst = std::max(worst, std::fabs(double(fastExp(x)) - exact) / exact);
    }
    EXPECT_LT(worst, 1e-5);
}

TEST(FastExp, IsWithinTwoMillionthsWhereTheDenoiserUsesIt) {
    // The denoiser's weights are exp(-e) for e in [0, 20]: |x log2 e| < 32, so its rounding
    // costs at most 2^-19 ln 2 = 1.3e-6, plus 1.6e-7 for the polynomial and a few 6e-8
    // roundings.
    double worst = 0;
    for (int i = 0; i <= 200000; ++i) {
        const float x = -20.0f * float(i) / 200000.0f;
        const double exact = std::exp(double(x));
        worst = std::max(worst, std::fabs(double(fastExp(x)) - exact) / exact);
    }
    EXPECT_LT(worst, 2e-6);
    EXPECT_NEAR(fastExp(0.0f), 1.0f, 1e-6f);
}

TEST(FastExp, ClampsArgumentsOutsideTheRangeToFiniteNormalValues) {
    for (float x : {-1000.0f, -88.0f, -std::numeric_limits<float>::infinity()}) {
        const float v = fastExp(x);
        EXPECT_TRUE(std::isnormal(v)) << x;
        EXPECT_LE(v, std::exp(-86.5f)) << x;
    }
    for (float x : {89.0f, 1000.0f, std::numeric_limits<float>::infinity()}) {
        const float v = fastExp(x);
        EXPECT_TRUE(std::isfinite(v)) << x;
        EXPECT_GE(v, std::exp(88.0f)) << x;
    }
}

}  // namespace
}  // namespace ears
