// Spectrum and colour parsing: constants, wavelength lists through the CIE functions,
// sRGB decoding.
#include <gtest/gtest.h>

#include "scene/loader/spectrum.h"

namespace ears {

TEST(LoaderSpectrum, ConstantSpectrumIsWhite) {
    for (float v : {1.0f, 0.5f, 3.0f}) {
        // Over the whole integration range the constant must map to (v, v, v) exactly.
        const Rgb c = sampledSpectrumToRgb({{360.0f, v}, {830.0f, v}});
        EXPECT_NEAR(c.r, v, 1e-5f * v);
        EXPECT_NEAR(c.g, v, 1e-5f * v);
        EXPECT_NEAR(c.b, v, 1e-5f * v);
    }
    EXPECT_EQ(sampledSpectrumToRgb({{550.0f, 0.3f}}), Rgb(0.3f));
}

TEST(LoaderSpectrum, FlatVisibleRangeIsNearlyGrey) {
    // Mitsuba scenes often give 400..700 nm only; the tails carry little weight.
    const Rgb c = sampledSpectrumToRgb({{400, 0.78f}, {500, 0.78f}, {600, 0.78f}, {700, 0.78f}});
    EXPECT_NEAR(c.r, 0.78f, 0.03f);
    EXPECT_NEAR(c.g, 0.78f, 0.03f);
    EXPECT_NEAR(c.b, 0.78f, 0.05f);
}

TEST(LoaderSpectrum, NarrowSpectraHaveTheExpectedHue) {
    const auto narrow = [](float centre) {
        return sampledSpectrumToRgb({{centre - 5, 0}, {centre, 1}, {centre + 5, 0}});
    };
    const Rgb red = narrow(620), green = narrow(530), blue = narrow(450);
    EXPECT_GT(red.r, 5 * std::fabs(red.g));
    EXPECT_GT(red.r, 5 * std::fabs(red.b));
    EXPECT_GT(green.g, 2 * std::fabs(green.r));
    EXPECT_GT(green.g, 2 * std::fabs(green.b));
    EXPECT_GT(blue.b, 2 * std::fabs(blue.r));
    EXPECT_GT(blue.b, 2 * std::fabs(blue.g));
}

TEST(LoaderSpectrum, ColourMatchingFunctionsPeakWhereCieDoes) {
    // CIE 1931: ybar peaks at 555 nm with 1.0, xbar near 600 nm with 1.06, zbar near 445 nm.
    EXPECT_NEAR(cieY(555), 1.0f, 0.02f);
    EXPECT_NEAR(cieX(600), 1.06f, 0.03f);
    EXPECT_NEAR(cieZ(445), 1.78f, 0.06f);
    EXPECT_LT(cieY(400), 0.01f);
    EXPECT_LT(cieY(700), 0.01f);
}

}  // namespace ears
