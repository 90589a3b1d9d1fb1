#include "core/image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/image_header_check.h"

namespace ears {

float srgbToLinear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

Image readExr(const std::string& path, int64_t maxPixels) {
    checkExrHeaders(path, maxPixels);
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        // checkExrHeaders has bounded the window (to maxPixels pixels), so it fits an int.
        const int width = dw.max.x - dw.min.x + 1;
        const int height = dw.max.y - dw.min.y + 1;
        const Imf::ChannelList& channels = file.header().channels();
        const bool hasRgb =
            channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
        const bool hasY = channels.findChannel("Y") != nullptr;
        if (!hasRgb && !hasY)
            throw InputError(path + ": EXR file has neither R,G,B nor Y channels");
        std::vector<float> r(size_t(width) * height), g(r.size()), b(r.size());
        Imf::FrameBuffer fb;
        const size_t xs = sizeof(float), ys = sizeof(float) * width;
        auto slice = [&](std::vector<float>& v) {
            char* base =
                reinterpret_cast<char*>(v.data()) -
                (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * width) * ptrdiff_t(sizeof(float));
            return Imf::Slice(Imf::FLOAT, base, xs, ys, 1, 1, 0.0);
        };
        if (hasRgb) {
            fb.insert("R", slice(r));
            fb.insert("G", slice(g));
            fb.insert("B", slice(b));
        } else {
            fb.insert("Y", slice(r));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        Image img(width, height);
        for (size_t i = 0; i < r.size(); ++i)
            img.pixels()[i] = hasRgb ? Rgb(r[i], g[i], b[i]) : Rgb(r[i]);
        return img;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read EXR image (" + e.what() + ")");
    }
}

Image readLdr(const std::string& path, bool linear, int64_t maxPixels) {
    int w = 0, h = 0, n = 0;
    if (!stbi_info(path.c_str(), &w, &h, &n))
        throw InputError(path + ": cannot read image (" + std::string(stbi_failure_reason()) + ")");
    checkImageSize(path, w, h, maxPixels);
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
    if (!data)
        throw InputError(path + ": cannot read image (" + std::string(stbi_failure_reason()) + ")");
    Image img(w, h);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        Rgb c;
        for (int k = 0; k < 3; ++k) {
            const float v = data[3 * i + k] / 255.0f;
            c[k] = linear ? v : srgbToLinear(v);
        }
        img.pixels()[i] = c;
    }
    stbi_image_free(data);
    return img;
}

}  // namespace

Image readImage(const std::string& path, bool linear, int64_t maxPixels) {
    if (!std::filesystem::exists(path)) throw InputError(path + ": image file not found");
    const std::string ext = lowerExtension(path);
    if (ext == ".exr") return readExr(path, maxPixels);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga" || ext == ".bmp")
        return readLdr(path, linear, maxPixels);
    throw InputError(path + ": unsupported image format '" + ext +
                     "' (expected .exr, .png, .jpg, .jpeg, .tga or .bmp)");
}

void writeExr(const std::string& path, const Image& rgb, const std::vector<ImageLayer>& layers) {
    const int w = rgb.width(), h = rgb.height();
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    auto addImage = [&](const std::string& prefix, const Image& img) {
        char* base = const_cast<char*>(reinterpret_cast<const char*>(img.pixels().data()));
        for (int k = 0; k < 3; ++k) {
            const std::string name = prefix.empty() ? names[k] : prefix + "." + names[k];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            fb.insert(name, Imf::Slice(Imf::FLOAT, base + k * sizeof(float), sizeof(Rgb),
                                       sizeof(Rgb) * size_t(w)));
        }
    };
    addImage("", rgb);
    for (const auto& [name, img] : layers) {
        if (img && img->width() == w && img->height() == h) addImage(name, *img);
    }
    try {
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(h);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": cannot write EXR (" + e.what() + ")");
    }
}

std::string encodePng(const Image& rgb, float exposureScale) {
    const int w = rgb.width(), h = rgb.height();
    std::vector<uint8_t> bytes(size_t(w) * h * 3);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        const Rgb& c = rgb.pixels()[i];
        for (int k = 0; k < 3; ++k) {
            float v = c[k] * exposureScale;
            if (!std::isfinite(v)) v = 0;
            v = linearToSrgb(clampValue(v, 0.0f, 1.0f));
            bytes[3 * i + k] = static_cast<uint8_t>(clampValue(v * 255.0f + 0.5f, 0.0f, 255.0f));
        }
    }
    std::string out;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
    };
    if (!stbi_write_png_to_func(append, &out, w, h, 3, bytes.data(), w * 3))
        throw std::runtime_error("cannot encode a PNG image");
    return out;
}

void writePng(const std::string& path, const Image& rgb, float exposureScale) {
    const std::string bytes = encodePng(rgb, exposureScale);
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write PNG");
}

size_t zeroNonFinite(Image& image) {
    size_t zeroed = 0;
    for (Rgb& p : image.pixels())
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(p[c])) {
                p[c] = 0.0f;
                ++zeroed;
            }
    return zeroed;
}

size_t repairTexels(Image& image) {
    size_t repaired = 0;
    for (Rgb& p : image.pixels())
        for (int c = 0; c < 3; ++c)
            if (!(p[c] >= 0.0f) || !std::isfinite(p[c])) {
                p[c] = 0.0f;
                ++repaired;
            }
    return repaired;
}

}  // namespace ears
