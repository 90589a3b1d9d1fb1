// bfloat16 conversion: error within half a unit in the last place of the 8-bit significand over
// the whole float range, ties to even, saturation of finite values, and the specials.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>

#include "core/bfloat16.h"
#include "core/rng.h"

namespace ears {
namespace {

TEST(Bfloat16, RoundsToNearestWithinHalfAnUlp) {
    Pcg32 rng(3, 5);
    for (int i = 0; i < 200000; ++i) {
        // Log-uniform magnitudes from 1e-30 to 1e30, both signs.
        const float magnitude = std::pow(10.0f, 60.0f * rng.nextFloat() - 30.0f);
        const float v = rng.nextFloat() < 0.5f ? -magnitude : magnitude;
        const float r = fromBfloat16(toBfloat16(v));
        // 8 significant bits: the unit in the last place is 2^(e - 7) for |v| in
        // [2^e, 2^(e+1)), and round to nearest is off by at most half of it.
        ASSERT_LE(std::fabs(r - v), std::ldexp(1.0f, std::ilogb(v) - 8)) << v;
    }
    // Exactly representable values survive unchanged.
    for (float v : {0.0f, -0.0f, 1.0f, -2.5f, 12.5f, 25.0f, 0.375f, 1e-40f * 0.0f})
        EXPECT_EQ(fromBfloat16(toBfloat16(v)), v);
    // Ties go to the even significand: 1 + 2^-8 lies halfway between 1 and 1 + 2^-7.
    EXPECT_EQ(fromBfloat16(toBfloat16(1.0f + std::ldexp(1.0f, -8))), 1.0f);
    const float odd = 1.0f + std::ldexp(1.0f, -7);
    EXPECT_EQ(fromBfloat16(toBfloat16(odd + std::ldexp(1.0f, -8))), 1.0f + std::ldexp(1.0f, -6));
}

TEST(Bfloat16, FiniteValuesStayFiniteAndSpecialsSurvive) {
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_TRUE(std::isfinite(fromBfloat16(toBfloat16(FLT_MAX))));
    EXPECT_GT(fromBfloat16(toBfloat16(FLT_MAX)), 3e38f);
    EXPECT_TRUE(std::isfinite(fromBfloat16(toBfloat16(-FLT_MAX))));
    EXPECT_EQ(fromBfloat16(toBfloat16(inf)), inf);
    EXPECT_EQ(fromBfloat16(toBfloat16(-inf)), -inf);
    EXPECT_TRUE(std::isnan(fromBfloat16(toBfloat16(std::nanf("")))));
    // Subnormals keep their sign and stay tiny.
    const float tiny = fromBfloat16(toBfloat16(1e-39f));
    EXPECT_GE(tiny, 0.0f);
    EXPECT_LT(tiny, 2e-39f);
}

}  // namespace
}  // namespace ears
