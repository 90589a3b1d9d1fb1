// The feature-guided denoiser on a synthetic image with known ground truth.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "rrs/denoiser.h"

namespace ears {
namespace {

struct Scene {
    Image truth, noisy, albedo, normal, variance;
};

constexpr int kW = 128, kH = 96, kEdge = 64;

// Two materials split at x = 64 (a hard albedo edge), a wall/floor crease at y = 60 (a
// normal edge), smooth shading, and Gaussian noise with a known relative deviation.
Scene makeScene(float relativeNoise, uint64_t seed) {
    Scene s{Image(kW, kH), Image(kW, kH), Image(kW, kH), Image(kW, kH), Image(kW, kH)};
    Pcg32 rng(seed, 3);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const Rgb a = x < kEdge ? Rgb(0.8f, 0.3f, 0.2f) : Rgb(0.1f, 0.5f, 0.7f);
            const bool floor = y >= 60;
            const Vec3 n = floor ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
            const float shading =
                (floor ? 1.5f : 0.6f) * (0.6f + 0.4f * std::sin(float(x) * 0.05f + float(y) * 0.03f));
            const Rgb t = a * shading;
            s.truth.at(x, y) = t;
            s.albedo.at(x, y) = a;
            s.normal.at(x, y) = Rgb(n.x, n.y, n.z);
            Rgb v;
            for (int c = 0; c < 3; ++c) {
                // Box-Muller.
                const float u1 = std::max(rng.nextFloat(), 1e-7f), u2 = rng.nextFloat();
                const float g = std::sqrt(-2 * std::log(u1)) * std::cos(kTwoPi * u2);
                const float sd = relativeNoise * t[c];
                v[c] = t[c] + sd * g;
                s.variance.at(x, y)[c] = sd * sd;
            }
            s.noisy.at(x, y) = v;
        }
    return s;
}

double relMse(const Image& img, const Image& truth, int x0 = 0, int x1 = kW) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = x0; x < x1; ++x)
            for (int c = 0; c < 3; ++c) {
                const double t = truth.at(x, y)[c];
                sum += std::pow(img.at(x, y)[c] - t, 2) / (t * t + 1e-2);
                ++n;
            }
    return sum / n;
}

TEST(Denoiser, ReducesRelativeErrorByAnOrderOfMagnitude) {
    const Scene s = makeScene(0.5f, 1);
    const Image out = denoise(s.noisy, s.albedo, s.normal, s.variance);
    const double before = relMse(s.noisy, s.truth), after = relMse(out, s.truth);
    EXPECT_LT(after, 0.1 * before) << "noisy " << before << ", denoised " << after;
}

TEST(Denoiser, KeepsAlbedoEdges) {
    const Scene s = makeScene(0.5f, 2);
    const Image out = denoise(s.noisy, s.albedo, s.normal, s.variance);
    // Two columns either side of the edge: a filter that mixes the materials gets errors of
    // order one here (the albedos differ by up to 8x per channel).
    const double edge = relMse(out, s.truth, kEdge - 2, kEdge + 2);
    const double before = relMse(s.noisy, s.truth, kEdge - 2, kEdge + 2);
    EXPECT_LT(edge, 0.15 * before) << "noisy " << before << ", denoised " << edge;
    // Without the albedo and normal guides the same filter blurs the edge more.
    const Image unguided = denoise(s.noisy, Image(), Image(), s.variance);
    EXPECT_GT(relMse(unguided, s.truth, kEdge - 2, kEdge + 2), 2 * edge);
}

TEST(Denoiser, WorksWithoutAVarianceBuffer) {
    const Scene s = makeScene(0.5f, 3);
    const Image out = denoise(s.noisy, s.albedo, s.normal, Image());
    EXPECT_LT(relMse(out, s.truth), 0.3 * relMse(s.noisy, s.truth));
}

TEST(Denoiser, NoiseFreeImageIsKept) {
    const Scene s = makeScene(0.0f, 4);
    const Image out = denoise(s.truth, s.albedo, s.normal, s.variance);
    EXPECT_LT(relMse(out, s.truth), 1e-4);
}

TEST(Denoiser, NonFinitePixelsDoNotSpread) {
    Scene s = makeScene(0.3f, 5);
    s.noisy.at(30, 30) = Rgb(NAN);
    s.noisy.at(90, 20) = Rgb(INFINITY);
    const Image out = denoise(s.noisy, s.albedo, s.normal, s.variance);
    for (const Rgb& p : out.pixels()) ASSERT_TRUE(p.isFinite());
    EXPECT_LT(relMse(out, s.truth), 0.1 * relMse(makeScene(0.3f, 5).noisy, s.truth));
}

TEST(Denoiser, RejectsMismatchedBuffers) {
    const Scene s = makeScene(0.1f, 6);
    EXPECT_THROW(denoise(s.noisy, Image(4, 4), s.normal, s.variance), std::invalid_argument);
}

}  // namespace
}  // namespace ears
