// Texture plugins: bitmap lookups (v flip, filtering, wrapping) and checkerboards.
#include <cmath>
#include "core/image.h"
#include "loader_fixture.h"
#include "scene/textures/bitmap_texture.h"
#include "scene/textures/checkerboard_texture.h"

namespace ears::test {

namespace {
// 2x2 image: top row red, green; bottom row blue, white.
Image fourColours() {
    Image img(2, 2);
    img.at(0, 0) = Rgb(1, 0, 0);
    img.at(1, 0) = Rgb(0, 1, 0);
    img.at(0, 1) = Rgb(0, 0, 1);
    img.at(1, 1) = Rgb(1, 1, 1);
    return img;
}
}  // namespace

TEST(LoaderBitmapTexture, VZeroIsTheTopRowAndNearestPicksTexels) {
    const BitmapTexture t(fourColours(), TextureFilter::Nearest, TextureWrap::Repeat, Transform());
    EXPECT_EQ(t.eval({0.25f, 0.75f}), Rgb(0, 0, 1));  // bottom-left (v = 0.75)
    EXPECT_EQ(t.eval({0.75f, 0.75f}), Rgb(1, 1, 1));
    EXPECT_EQ(t.eval({0.25f, 0.25f}), Rgb(1, 0, 0));  // top-left (v = 0.25)
    EXPECT_EQ(t.eval({1.25f, 0.25f}), Rgb(1, 0, 0));  // repeat
    EXPECT_NEAR(t.mean().r, 0.5f, 1e-6f);
}

TEST(LoaderBitmapTexture, BilinearInterpolatesBetweenTexelCentres) {
    const BitmapTexture t(fourColours(), TextureFilter::Bilinear, TextureWrap::Clamp, Transform());
    const Rgb centre = t.eval({0.5f, 0.5f});
    EXPECT_NEAR(centre.r, 0.5f, 1e-6f);
    EXPECT_NEAR(centre.g, 0.5f, 1e-6f);
    EXPECT_NEAR(centre.b, 0.5f, 1e-6f);
    const Rgb left = t.eval({0.25f, 0.5f});  // halfway between red (top) and blue (bottom)
    EXPECT_NEAR(left.r, 0.5f, 1e-6f);
    EXPECT_NEAR(left.b, 0.5f, 1e-6f);
    EXPECT_NEAR(left.g, 0.0f, 1e-6f);
    // Clamp: beyond the edge the edge texel holds.
    EXPECT_EQ(t.eval({-3.0f, 0.75f}), Rgb(0, 0, 1));
}

TEST(LoaderBitmapTexture, MirrorWrapReflects) {
    const BitmapTexture t(fourColours(), TextureFilter::Nearest, TextureWrap::Mirror, Transform());
    EXPECT_EQ(t.eval({1.25f, 0.75f}), Rgb(1, 1, 1));  // mirrored: x texel 1
    EXPECT_EQ(t.eval({1.75f, 0.75f}), Rgb(0, 0, 1));
}

TEST(LoaderCheckerboard, QuartersAndToUv) {
    const CheckerboardTexture t(Rgb(0.4f), Rgb(0.2f), Transform());
    EXPECT_EQ(t.eval({0.25f, 0.25f}), Rgb(0.4f));
    EXPECT_EQ(t.eval({0.75f, 0.75f}), Rgb(0.4f));
    EXPECT_EQ(t.eval({0.75f, 0.25f}), Rgb(0.2f));
    EXPECT_EQ(t.eval({0.25f, 0.75f}), Rgb(0.2f));
    EXPECT_NEAR(t.mean().r, 0.3f, 1e-6f);
    const CheckerboardTexture scaled(Rgb(1), Rgb(0), Transform::scale(Vec3(4, 4, 1)));
    EXPECT_EQ(scaled.eval({0.1f, 0.1f}), Rgb(1));  // (0.4, 0.4): both lower halves
    EXPECT_EQ(scaled.eval({0.2f, 0.1f}), Rgb(0));  // (0.8, 0.4); unscaled it would be color0
}

TEST_F(LoaderTest, BitmapTextureLoadsFromScene) {
    Image img(4, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) img.at(x, y) = Rgb(float(x), float(y), 0.5f);
    writeExr(path("tex.exr"), img);
    const auto scene = load(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance">
          <string name="filename" value="tex.exr"/>
          <string name="filter_type" value="nearest"/>
          <string name="wrap_mode" value="clamp"/>
        </texture></bsdf></shape></scene>)");
    EXPECT_FALSE(warned("unused")) << allWarnings();
    EXPECT_EQ(scene->shapes.size(), 1u);
}

// NaN, infinite and negative texels of a bitmap or an envmap are set to 0 on loading, and
// the warning counts them (issue 12: they used to reach the image).
TEST_F(LoaderTest, NonFiniteTexelsAreRepairedAndCounted) {
    Image img(4, 2);
    for (Rgb& p : img.pixels()) p = Rgb(0.5f);
    img.at(1, 0) = Rgb(NAN, 0.5f, 0.5f);
    img.at(2, 1) = Rgb(0.5f, INFINITY, -1.0f);
    writeExr(path("bad.exr"), img);
    load(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="bad.exr"/>
        </texture></bsdf></shape></scene>)");
    EXPECT_TRUE(warned("bad.exr")) << allWarnings();
    EXPECT_TRUE(warned("': 3 ")) << allWarnings();
    warnings_.clear();
    load(R"(<scene version="3.0.0"><emitter type="envmap"><string name="filename" value="bad.exr"/>
        </emitter><shape type="cube"/></scene>)");
    EXPECT_TRUE(warned("envmap")) << allWarnings();
    EXPECT_TRUE(warned("': 3 ")) << allWarnings();
}

}  // namespace ears::test
