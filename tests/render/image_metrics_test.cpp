// The error metrics of method comparisons (render/image_metrics.h) against hand-computed
// values.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/rng.h"
#include "render/image_metrics.h"
#include "rrs/image_statistics.h"

namespace ears {
namespace {

TEST(ImageMetrics, RelativeMseDividesBySquaredReferencePlusEpsilonAndDiscardsTheWorst) {
    Image ref(100, 100), img(100, 100);
    for (auto& p : ref.pixels()) p = Rgb(0.5f);
    for (auto& p : img.pixels()) p = Rgb(0.6f);
    // every pixel: (0.1)^2 / (0.25 + 0.01)
    const double each = 0.01 / 0.26;
    EXPECT_NEAR(relativeMse(img, ref), each, 1e-6);
    // One firefly in 10,000 pixels is the 0.01 % the metric discards.
    img.pixels()[4321] = Rgb(500.0f);
    EXPECT_NEAR(relativeMse(img, ref), each, 1e-6);
    EXPECT_GT(relativeMse(img, ref, 0.0), 100 * each);
    // A NaN pixel is the worst one: discarded too.
    img.pixels()[4321] = Rgb(NAN);
    EXPECT_NEAR(relativeMse(img, ref), each, 1e-6);
    EXPECT_THROW(relativeMse(Image(2, 2), ref), std::invalid_argument);
}

TEST(ImageMetrics, MeanSquaredErrorOverEveryPixelAndChannel) {
    Image ref(2, 1), img(2, 1);
    ref.pixels()[0] = Rgb(1, 2, 3);
    img.pixels()[0] = Rgb(1, 2, 4);  // squared error 1 in one channel
    ref.pixels()[1] = Rgb(0.0f);
    img.pixels()[1] = Rgb(0.0f, 0.0f, 2.0f);  // 4
    EXPECT_DOUBLE_EQ(meanSquaredError(img, ref), (1.0 + 4.0) / 6.0);
    EXPECT_THROW(meanSquaredError(Image(1, 1), ref), std::invalid_argument);
}

// What the learning methods minimise is what the renderer reports: with the reference as
// the pixel estimate, the mean squared relative error of one sample per pixel is the
// relative MSE of that image (render/image_metrics.h, nothing discarded).
TEST(ImageMetrics, TheLearningMethodsRelativeErrorIsTheReportedRelativeMse) {
    Pcg32 rng(5, 1);
    const int w = 23, h = 17;
    Image image(w, h), reference(w, h);
    double sum = 0;
    for (size_t i = 0; i < image.pixels().size(); ++i) {
        // Dark to bright pixels, where the two forms differ most and least.
        const auto value = [&] { return float(std::pow(10.0, -3.0 + 3.5 * rng.nextDouble())); };
        reference.pixels()[i] = Rgb(value(), value(), value());
        image.pixels()[i] = Rgb(value(), value(), value());
        sum += squaredRelativeError(image.pixels()[i], reference.pixels()[i]);
    }
    const double relmse = relativeMse(image, reference, 0.0);
    EXPECT_NEAR(sum / double(image.pixels().size()), relmse, 1e-6 * relmse);
}

}  // namespace
}  // namespace ears
