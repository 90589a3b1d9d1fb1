// RGB float images and their file formats: OpenEXR (read/write, extra layers),
// PNG/JPEG (read through stb_image), sRGB PNG previews (write through stb_image_write).
#pragma once

#include <cstdint>

#include <string>
#include <utility>
#include <vector>

#include "core/rgb.h"

namespace ears {

class Image {
public:
    Image() = default;
    Image(int width, int height)
        : width_(width), height_(height), pixels_(size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return pixels_.empty(); }
    Rgb& at(int x, int y) { return pixels_[size_t(y) * width_ + x]; }
    const Rgb& at(int x, int y) const { return pixels_[size_t(y) * width_ + x]; }
    std::vector<Rgb>& pixels() { return pixels_; }
    const std::vector<Rgb>& pixels() const { return pixels_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<Rgb> pixels_;
};

// Images whose header declares more pixels than this are refused before anything is
// allocated: 2^30 pixels (32768 x 32768, 12 GiB as float RGB) is beyond any texture or
// environment map in use, so a larger count means a corrupt or hostile header, which would
// otherwise cost a multi-gigabyte allocation and a long fill before the decoder fails.
inline constexpr int64_t kMaxImagePixels = int64_t(1) << 30;

// Reads an EXR (RGB or Y channels, any pixel type) or an 8-bit PNG/JPEG (converted from
// sRGB to linear unless `linear` is set). Throws InputError naming the path on failure,
// including an image of more than `maxPixels` pixels (checked from the header).
Image readImage(const std::string& path, bool linear = false, int64_t maxPixels = kMaxImagePixels);

// A named extra layer of an EXR file, e.g. {"albedo", image}. Channels are written as
// "<name>.R", "<name>.G", "<name>.B".
using ImageLayer = std::pair<std::string, const Image*>;

// Writes 32-bit float RGB with optional extra layers. Throws on I/O failure.
void writeExr(const std::string& path, const Image& rgb,
              const std::vector<ImageLayer>& layers = {});
// Writes an 8-bit sRGB PNG (values clamped to [0,1] after exposure scaling).
void writePng(const std::string& path, const Image& rgb, float exposureScale = 1.0f);
// The same PNG's bytes (for writing with render/output_files).
std::string encodePng(const Image& rgb, float exposureScale = 1.0f);

// Sets NaN, infinite and negative texel values to 0 and returns how many there were (image
// files used as lights or textures may carry them; the loader reports the repair).
size_t repairTexels(Image& image);
// Sets NaN and infinite values to 0 (negative ones stay: normals and signed layers hold
// them) and returns how many there were: the renderer's output never holds either.
size_t zeroNonFinite(Image& image);

float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace ears
