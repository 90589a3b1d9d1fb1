#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/image.h"

namespace ears {
namespace {

TEST(Image, ExrRoundTripKeepsFloatsAndLayers) {
    Image img(5, 3), extra(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            img.at(x, y) = Rgb(float(x) + 0.25f, float(y) * 1e3f, -1.5f);
            extra.at(x, y) = Rgb(1e-8f, 2, 3);
        }
    const std::string path =
        (std::filesystem::temp_directory_path() / "ears_image_test.exr").string();
    writeExr(path, img, {{"albedo", &extra}});
    const Image back = readImage(path);
    ASSERT_EQ(back.width(), 5);
    ASSERT_EQ(back.height(), 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) EXPECT_EQ(back.at(x, y), img.at(x, y));
    std::filesystem::remove(path);
}

TEST(Image, PngPreviewIsWrittenAndReadBack) {
    Image img(4, 4);
    for (auto& p : img.pixels()) p = Rgb(0.5f, 0.0f, 2.0f);
    const std::string path =
        (std::filesystem::temp_directory_path() / "ears_image_test.png").string();
    writePng(path, img);
    const Image back = readImage(path);
    // 8-bit quantization through sRGB: within one code value of the clamped input.
    EXPECT_NEAR(back.at(1, 1).r, 0.5f, 0.01f);
    EXPECT_EQ(back.at(1, 1).g, 0.0f);
    EXPECT_EQ(back.at(1, 1).b, 1.0f);
    std::filesystem::remove(path);
}

TEST(Image, MissingFileNamesThePath) {
    try {
        readImage("/nonexistent/dir/texture.png");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/texture.png"), std::string::npos);
    }
}

TEST(Image, SrgbConversionsInvertEachOther) {
    for (float v = 0; v <= 1.0f; v += 0.01f) EXPECT_NEAR(srgbToLinear(linearToSrgb(v)), v, 1e-5f);
}

}  // namespace
}  // namespace ears
