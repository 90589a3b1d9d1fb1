// The film's sums: mean, sample variance, and a film without variance sums (the learning
// loop's) giving the same mean.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "render/film.h"

namespace ears {
namespace {

TEST(Film, MeanAndSampleVarianceMatchTheSamples) {
    Film film(2, 1, false);
    // Pixel (0, 0): 1, 2, 3, 6 -> mean 3, unbiased variance (4 + 1 + 0 + 9) / 3 = 14 / 3.
    for (float v : {1.0f, 2.0f, 3.0f, 6.0f}) film.addSample(0, 0, Rgb(v, 2 * v, 0));
    film.addSample(1, 0, Rgb(5.0f));
    const Image mean = film.mean(), variance = film.sampleVariance();
    EXPECT_FLOAT_EQ(mean.at(0, 0).r, 3.0f);
    EXPECT_FLOAT_EQ(mean.at(0, 0).g, 6.0f);
    EXPECT_FLOAT_EQ(variance.at(0, 0).r, 14.0f / 3.0f);
    EXPECT_FLOAT_EQ(variance.at(0, 0).g, 4 * 14.0f / 3.0f);
    EXPECT_EQ(variance.at(0, 0).b, 0.0f);
    EXPECT_FLOAT_EQ(mean.at(1, 0).g, 5.0f);
    EXPECT_EQ(variance.at(1, 0).r, 0.0f);  // one sample: no variance estimate
    EXPECT_EQ(film.sampleCount(0, 0), 4u);
}

TEST(Film, WithoutVarianceSumsKeepsTheSameMean) {
    Film full(8, 8, false), lean(8, 8, false, /*variance=*/false);
    Pcg32 rng(5, 9);
    for (int i = 0; i < 1000; ++i) {
        const int x = int(rng.nextUint() % 8), y = int(rng.nextUint() % 8);
        const Rgb L(rng.nextFloat(), 10 * rng.nextFloat(), 0.1f * rng.nextFloat());
        full.addSample(x, y, L);
        lean.addSample(x, y, L);
    }
    const Image a = full.mean(), b = lean.mean(), v = lean.sampleVariance();
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            EXPECT_EQ(a.at(x, y).r, b.at(x, y).r);
            EXPECT_EQ(a.at(x, y).g, b.at(x, y).g);
            EXPECT_EQ(a.at(x, y).b, b.at(x, y).b);
            EXPECT_EQ(full.sampleCount(x, y), lean.sampleCount(x, y));
            EXPECT_EQ(v.at(x, y).g, 0.0f);  // documented: zero without the sums
        }
}

}  // namespace
}  // namespace ears
