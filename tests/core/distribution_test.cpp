#include <gtest/gtest.h>

#include "core/distribution.h"
#include "core/rng.h"
#include "support/statistics.h"

namespace ears {
namespace {

TEST(Distribution1D, SamplesFollowTheWeights) {
    const std::vector<float> w{1, 0, 3, 6, 0.5f};
    Distribution1D d(w);
    Pcg32 rng(3, 4);
    const int n = 200000;
    std::vector<double> observed(w.size(), 0.0), expected(w.size());
    for (int i = 0; i < n; ++i) observed[d.sample(rng.nextFloat())] += 1;
    for (size_t i = 0; i < w.size(); ++i) expected[i] = n * w[i] / 10.5;
    EXPECT_EQ(observed[1], 0.0) << "a zero-weight cell was sampled";
    const auto r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
    EXPECT_NEAR(d.pmf(3), 6 / 10.5, 1e-6);
}

TEST(Distribution1D, ReusedRandomNumberIsUniform) {
    Distribution1D d({2, 1, 1});
    Pcg32 rng(5, 6);
    std::vector<double> observed(10, 0.0);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        float u = rng.nextFloat();
        d.sampleReuse(u);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        observed[size_t(u * 10)] += 1;
    }
    const auto r = test::chiSquareTest(observed, std::vector<double>(10, n / 10.0));
    EXPECT_GT(r.pValue, 1e-4) << r.message;
}

TEST(Distribution1D, ExtremeInputsStayFinite) {
    Distribution1D allZero({0, 0, 0});
    EXPECT_TRUE(allZero.empty());
    Distribution1D withNan({1, std::nanf(""), 1});
    EXPECT_EQ(withNan.pmf(1), 0.0f);
    EXPECT_NEAR(withNan.pmf(0), 0.5f, 1e-6);
}

TEST(Distribution2D, PdfMatchesSamplingDensity) {
    const size_t w = 8, h = 4;
    std::vector<float> weights(w * h);
    for (size_t i = 0; i < weights.size(); ++i) weights[i] = float((i * 7) % 5);
    Distribution2D d(weights, w, h);
    Pcg32 rng(7, 8);
    const int n = 200000;
    std::vector<double> observed(w * h, 0.0), expected(w * h);
    double total = 0;
    for (float x : weights) total += x;
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        const Vec2 uv = d.sample(rng.next2D(), &pdf);
        const size_t cx = std::min(w - 1, size_t(uv.x * w)), cy = std::min(h - 1, size_t(uv.y * h));
        ASSERT_NEAR(pdf, d.pdf(uv), 1e-3f * pdf);
        observed[cy * w + cx] += 1;
    }
    for (size_t i = 0; i < weights.size(); ++i) expected[i] = n * weights[i] / total;
    const auto r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
}

}  // namespace
}  // namespace ears
