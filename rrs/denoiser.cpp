#include "rrs/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ears {

namespace {

// Albedo below this is treated as "no albedo" (black or missing surface): demodulating by
// it would amplify noise without bound.
constexpr float kMinAlbedo = 1e-3f;
constexpr float kVarianceEpsilon = 1e-10f;

void checkSize(const Image& img, const Image& ref, const char* what) {
    if (!img.empty() && (img.width() != ref.width() || img.height() != ref.height()))
        throw std::invalid_argument(std::string("denoise: ") + what +
                                    " buffer size differs from the colour image");
}

template <typename F>
void parallelRows(int height, F&& f) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& r) {
        for (int y = r.begin(); y != r.end(); ++y) f(y);
    });
}

// Per-channel variance of the 3 x 3 neighbourhood: a crude noise estimate when the
// renderer gives none (it also counts real detail as noise, which only makes the filter
// more cautious at edges because the colour weight is relative to it).
Image neighbourhoodVariance(const Image& c) {
    Image out(c.width(), c.height());
    parallelRows(c.height(), [&](int y) {
        for (int x = 0; x < c.width(); ++x) {
            Rgb sum, sum2;
            int n = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= c.width() || yy >= c.height()) continue;
                    const Rgb& v = c.at(xx, yy);
                    if (!v.isFinite()) continue;
                    sum += v;
                    sum2 += v * v;
                    ++n;
                }
            if (n == 0) continue;  // no finite neighbour: the pixel is invalid anyway
            const Rgb mean = sum / float(n);
            const Rgb var = sum2 / float(n) - mean * mean;
            out.at(x, y) = Rgb(std::max(var.r, 0.0f), std::max(var.g, 0.0f), std::max(var.b, 0.0f));
        }
    });
    return out;
}

// 3 x 3 Gaussian blur of the variance: a per-pixel variance from few samples is itself very
// noisy, and the colour weight divides by it (SVGF does the same).
Image blurVariance(const Image& v) {
    static constexpr float k[3] = {0.25f, 0.5f, 0.25f};
    Image out(v.width(), v.height());
    parallelRows(v.height(), [&](int y) {
        for (int x = 0; x < v.width(); ++x) {
            Rgb sum;
            float wsum = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= v.width() || yy >= v.height()) continue;
                    const float w = k[dx + 1] * k[dy + 1];
                    sum += v.at(xx, yy) * w;
                    wsum += w;
                }
            out.at(x, y) = sum / wsum;
        }
    });
    return out;
}

float squaredDistance(const Rgb& a, const Rgb& b) {
    const Rgb d = a - b;
    return d.r * d.r + d.g * d.g + d.b * d.b;
}

}  // namespace

Image denoise(const Image& color, const Image& albedo, const Image& normal, const Image& variance,
              const DenoiserParams& params) {
    checkSize(albedo, color, "albedo");
    checkSize(normal, color, "normal");
    checkSize(variance, color, "variance");
    const int w = color.width(), h = color.height();
    if (color.empty()) return color;

    // Demodulate: filter irradiance, whose variance scales with 1 / albedo^2.
    Image signal(w, h), modulation(w, h);
    const Image noise = variance.empty() ? neighbourhoodVariance(color) : variance;
    Image var(w, h);
    std::vector<uint8_t> valid(size_t(w) * h), nextValid(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Rgb a = albedo.empty() ? Rgb(1.0f) : albedo.at(x, y);
            for (int c = 0; c < 3; ++c)
                if (!(a[c] > kMinAlbedo)) a[c] = 1.0f;
            modulation.at(x, y) = a;
            const Rgb v = color.at(x, y);
            const Rgb n = noise.at(x, y);
            // A non-finite pixel is no tap for anyone; it takes the value of its neighbours.
            const bool ok = v.isFinite() && n.isFinite();
            valid[size_t(y) * w + x] = ok;
            signal.at(x, y) = ok ? v / a : Rgb(0.0f);
            var.at(x, y) = ok ? n / (a * a) : Rgb(0.0f);
        }

    static constexpr float kernel[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
    const float invColor = 1.0f / (params.colorSigma * params.colorSigma);
    const float invNormal = 1.0f / (params.normalSigma * params.normalSigma);
    const float invAlbedo = 1.0f / (params.albedoSigma * params.albedoSigma);

    const bool useNormal = !normal.empty(), useAlbedo = !albedo.empty();
    // Taps whose feature weight is below exp(-kCutoff) contribute nothing measurable.
    constexpr float kCutoff = 20.0f;
    Image next(w, h), nextVar(w, h);
    for (int level = 0; level < params.levels; ++level) {
        const int step = 1 << level;
        const Image blurred = blurVariance(var);
        parallelRows(h, [&](int y) {
            for (int x = 0; x < w; ++x) {
                const Rgb cp = signal.at(x, y);
                const Rgb vp = blurred.at(x, y);
                const float vpSum = vp.r + vp.g + vp.b;
                const Rgb np = useNormal ? normal.at(x, y) : Rgb();
                const Rgb ap = useAlbedo ? albedo.at(x, y) : Rgb();
                const bool centreValid = valid[size_t(y) * w + x];
                Rgb sum, sumVar;
                float wsum = 0;
                for (int j = -2; j <= 2; ++j) {
                    const int yy = y + j * step;
                    if (yy < 0 || yy >= h) continue;
                    for (int i = -2; i <= 2; ++i) {
                        const int xx = x + i * step;
                        if (xx < 0 || xx >= w || !valid[size_t(yy) * w + xx]) continue;
                        float e = 0;
                        if (useNormal) e += squaredDistance(np, normal.at(xx, yy)) * invNormal;
                        if (useAlbedo)
                            e += squaredDistance(ap, albedo.at(xx, yy)) * (invAlbedo / 3.0f);
                        if (e > kCutoff) continue;
                        const Rgb cq = signal.at(xx, yy);
                        if (centreValid) {
                            // Colour distance in units of the expected noise of the
                            // difference: about 1 when both pixels have the same true value.
                            const Rgb vq = blurred.at(xx, yy);
                            const float d2 = squaredDistance(cp, cq) /
                                             (vpSum + vq.r + vq.g + vq.b + kVarianceEpsilon);
                            e += std::max(d2 - 1.0f, 0.0f) * invColor;
                            // Also spares expf its slow underflow path.
                            if (e > kCutoff) continue;
                        }
                        const float wq = kernel[i + 2] * kernel[j + 2] * std::exp(-e);
                        sum += cq * wq;
                        sumVar += var.at(xx, yy) * (wq * wq);
                        wsum += wq;
                    }
                }
                // A valid centre has weight kernel^2 > 0; an invalid one with no valid tap
                // stays invalid for the next (wider) level.
                const bool ok = wsum > 0;
                nextValid[size_t(y) * w + x] = ok;
                next.at(x, y) = ok ? sum / wsum : Rgb(0.0f);
                nextVar.at(x, y) = ok ? sumVar / (wsum * wsum) : Rgb(0.0f);
            }
        });
        std::swap(signal, next);
        std::swap(var, nextVar);
        std::swap(valid, nextValid);
    }

    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) out.at(x, y) = signal.at(x, y) * modulation.at(x, y);
    return out;
}

}  // namespace ears
