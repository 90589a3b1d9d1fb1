#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "core/image.h"
#include "core/image_header_check.h"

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

// The output's last guard: NaN and infinities become 0 and are counted; negative values
// (normals) stay.
TEST(Image, ZeroNonFiniteCountsAndClearsOnlyNanAndInfinity) {
    Image image(3, 1);
    image.at(0, 0) = Rgb(NAN, -0.5f, 1.0f);
    image.at(1, 0) = Rgb(INFINITY, -INFINITY, 2.0f);
    image.at(2, 0) = Rgb(-1.0f, 0.0f, 3.0f);
    EXPECT_EQ(zeroNonFinite(image), 3u);
    EXPECT_EQ(image.at(0, 0).r, 0.0f);
    EXPECT_EQ(image.at(0, 0).g, -0.5f);
    EXPECT_EQ(image.at(1, 0).r, 0.0f);
    EXPECT_EQ(image.at(1, 0).g, 0.0f);
    EXPECT_EQ(image.at(2, 0).r, -1.0f);
    EXPECT_EQ(zeroNonFinite(image), 0u);
}

TEST(Image, MissingFileNamesThePath) {
    try {
        readImage("/nonexistent/dir/texture.png");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/texture.png"), std::string::npos);
    }
}

// The pixel limit is checked from the header: a 5 x 3 image is read under a limit of 15
// pixels and refused, with the declared size in the message, under a limit of 14.
TEST(Image, DeclaredSizeAboveTheLimitIsRefusedBeforeDecoding) {
    Image img(5, 3);
    for (auto& p : img.pixels()) p = Rgb(0.25f);
    for (const char* ext : {".exr", ".png"}) {
        const std::string path =
            (std::filesystem::temp_directory_path() / (std::string("ears_image_limit") + ext))
                .string();
        if (std::string(ext) == ".exr")
            writeExr(path, img, {});
        else
            writePng(path, img);
        EXPECT_EQ(readImage(path, false, 15).width(), 5) << ext;
        try {
            readImage(path, false, 14);
            ADD_FAILURE() << ext << ": expected InputError";
        } catch (const InputError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find(path), std::string::npos) << message;
            EXPECT_NE(message.find("5 x 3 pixels"), std::string::npos) << message;
        }
        std::filesystem::remove(path);
    }
}

// An EXR header attribute whose size field passes the end of the file is refused before
// OpenEXR allocates the declared size; so is one whose size disagrees with its content, and
// a file cut inside its header.
TEST(Image, ExrHeaderThatOverrunsTheFileIsAnInputError) {
    Image img(4, 2);
    const std::string path =
        (std::filesystem::temp_directory_path() / "ears_image_header.exr").string();
    writeExr(path, img, {});
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto expectError = [&](const std::string& content, const std::string& expected) {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
        try {
            readImage(path);
            ADD_FAILURE() << "expected InputError containing '" << expected << "'";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    };
    const size_t type = bytes.find(std::string("chlist") + '\0');
    ASSERT_NE(type, std::string::npos);
    std::string huge = bytes;
    huge.replace(type + 7, 4, "\xff\xff\xff\x7f");  // size field: 2^31 - 1
    expectError(huge, "attribute 'channels' declares 2147483647 bytes");
    // A size that fits in the file but not the channel list OpenEXR will read: OpenEXR reads
    // a channel list to its end and ignores the size, so the two readings would part.
    std::string longer = bytes;
    const uint32_t declared = uint8_t(bytes[type + 7]) | uint8_t(bytes[type + 8]) << 8;
    longer[type + 7] = char(declared + 4);
    expectError(longer, "holds " + std::to_string(declared) + " bytes where it declares " +
                            std::to_string(declared + 4));
    expectError(bytes.substr(0, type + 5), "truncated header");
    std::filesystem::remove(path);
}

// Data-window extents up to 2^32 each (differences of int32 corners): their product passes
// int64, and is still refused, not overflowed (the fuzzer's finding,
// tests/fuzz/crashes/image_reader/).
TEST(Image, HugeDeclaredSizesAreRefusedWithoutOverflow) {
    EXPECT_THROW(checkImageSize("x.exr", 3418189997, 3331637178, kMaxImagePixels), InputError);
    EXPECT_THROW(checkImageSize("x.exr", int64_t(1) << 32, int64_t(1) << 32, kMaxImagePixels),
                 InputError);
    EXPECT_THROW(checkImageSize("x.exr", 0, 5, kMaxImagePixels), InputError);
    EXPECT_NO_THROW(checkImageSize("x.exr", 32768, 32768, kMaxImagePixels));
    EXPECT_THROW(checkImageSize("x.exr", 32768, 32769, kMaxImagePixels), InputError);
}

TEST(Image, SrgbConversionsInvertEachOther) {
    for (float v = 0; v <= 1.0f; v += 0.01f) EXPECT_NEAR(srgbToLinear(linearToSrgb(v)), v, 1e-5f);
}

}  // namespace
}  // namespace ears
