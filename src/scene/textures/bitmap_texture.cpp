#include "scene/textures/bitmap_texture.h"

#include <cmath>

namespace ears {

namespace {

int wrapIndex(int i, int n, TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::Repeat: {
            const int m = i % n;
            return m < 0 ? m + n : m;
        }
        case TextureWrap::Mirror: {
            // Period 2n: 0..n-1 then n-1..0.
            int m = i % (2 * n);
            if (m < 0) m += 2 * n;
            return m < n ? m : 2 * n - 1 - m;
        }
        case TextureWrap::Clamp:
            return i < 0 ? 0 : (i >= n ? n - 1 : i);
    }
    return 0;
}

}  // namespace

BitmapTexture::BitmapTexture(Image image, TextureFilter filter, TextureWrap wrap,
                             const Transform& toUv)
    : image_(std::move(image)),
      filter_(filter),
      wrap_(wrap),
      toUv_(toUv),
      identityUv_(toUv.isIdentity()) {
    double sum[3] = {0, 0, 0};
    for (const Rgb& p : image_.pixels())
        for (int c = 0; c < 3; ++c) sum[c] += p[c];
    const double n = double(image_.pixels().size());
    if (n > 0) mean_ = Rgb(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

Rgb BitmapTexture::texel(int x, int y) const {
    return image_.at(wrapIndex(x, image_.width(), wrap_), wrapIndex(y, image_.height(), wrap_));
}

Rgb BitmapTexture::eval(Vec2 uvIn) const {
    Vec2 uv = uvIn;
    if (!identityUv_) {
        const Vec3 p = toUv_.applyPoint(Vec3(uv.x, uv.y, 0));
        uv = {p.x, p.y};
    }
    const int w = image_.width(), h = image_.height();
    // Mitsuba's convention: uv (0, 0) is the image's top-left texel corner (OBJ files get
    // their v flipped at load time instead).
    const float x = uv.x * float(w);
    const float y = uv.y * float(h);
    if (filter_ == TextureFilter::Nearest) return texel(int(std::floor(x)), int(std::floor(y)));
    // Bilinear between the four nearest texel centres.
    const float fx = x - 0.5f, fy = y - 0.5f;
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float tx = fx - x0f, ty = fy - y0f;
    const int x0 = int(x0f), y0 = int(y0f);
    return texel(x0, y0) * ((1 - tx) * (1 - ty)) + texel(x0 + 1, y0) * (tx * (1 - ty)) +
           texel(x0, y0 + 1) * ((1 - tx) * ty) + texel(x0 + 1, y0 + 1) * (tx * ty);
}

}  // namespace ears
