// Shared checks for the BSDF tests: sample/eval/pdf consistency, chi-square goodness of fit
// of sampled directions against pdf(), white-furnace energy, reciprocity, finiteness.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "scene/bsdf.h"
#include "scene/texture.h"
#include "support/statistics.h"

namespace ears::test {

inline TextureRef constantTexture(Rgb v) { return std::make_shared<ConstantTexture>(v); }
inline TextureRef constantTexture(float v) { return constantTexture(Rgb(v)); }

// Direction at polar angle theta (from +z) and azimuth phi, in degrees.
inline Vec3 directionDeg(float thetaDeg, float phiDeg) {
    const float t = thetaDeg * kPi / 180.0f, p = phiDeg * kPi / 180.0f;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

inline bool relativelyClose(double a, double b, double rel, double abs = 1e-6) {
    return std::fabs(a - b) <= rel * std::max(std::fabs(a), std::fabs(b)) + abs;
}

inline const BsdfQuery kQuery{};

// For every non-delta sample: weight == eval / pdf and sample.pdf == pdf(wo, wi), relative
// 1e-3 (float round-off through the half-vector and Fresnel terms). Returns the number of
// samples checked so callers can require that the smooth part was exercised.
inline int expectSampleConsistency(const Bsdf& bsdf, const Vec3& wo, int n, uint64_t seed) {
    Pcg32 rng(seed, 7);
    int checked = 0, failures = 0;
    for (int i = 0; i < n && failures < 5; ++i) {
        const float uLobe = rng.nextFloat();
        const Vec2 u = rng.next2D();
        const auto s = bsdf.sample(kQuery, wo, uLobe, u);
        if (!s) continue;
        const bool ok = s->weight.isFinite() && std::isfinite(s->pdf) && s->pdf > 0;
        if (!ok) {
            ADD_FAILURE() << "non-finite or non-positive sample: pdf " << s->pdf;
            ++failures;
            continue;
        }
        if (s->isDelta()) continue;
        ++checked;
        const float pdf = bsdf.pdf(kQuery, wo, s->wi);
        const Rgb f = bsdf.eval(kQuery, wo, s->wi);
        bool good = relativelyClose(s->pdf, pdf, 1e-3, 0);
        for (int c = 0; c < 3; ++c) good = good && relativelyClose(s->weight[c], f[c] / pdf, 1e-3);
        if (!good) {
            ++failures;
            ADD_FAILURE() << "sample " << i << " wi (" << s->wi.x << ", " << s->wi.y << ", "
                          << s->wi.z << "): sample pdf " << s->pdf << " vs pdf() " << pdf
                          << "; weight " << s->weight.r << " vs eval/pdf " << f.r / pdf;
        }
    }
    return checked;
}

// 3x3 Gauss-Legendre rule on a rectangle.
template <typename F>
double gaussRect(const F& f, double x0, double x1, double y0, double y1) {
    static const double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double cx = 0.5 * (x0 + x1), rx = 0.5 * (x1 - x0);
    const double cy = 0.5 * (y0 + y1), ry = 0.5 * (y1 - y0);
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) sum += gw[i] * gw[j] * f(cx + rx * gx[i], cy + ry * gx[j]);
    }
    return sum * rx * ry;
}

// Quad-tree refinement until the rule and its four children agree to `tolerance`.
template <typename F>
double adaptiveCubature(const F& f, double x0, double x1, double y0, double y1, double tolerance,
                        int depth, double coarse = -1) {
    if (coarse < 0) coarse = gaussRect(f, x0, x1, y0, y1);
    const double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
    const double c[4] = {gaussRect(f, x0, xm, y0, ym), gaussRect(f, xm, x1, y0, ym),
                         gaussRect(f, x0, xm, ym, y1), gaussRect(f, xm, x1, ym, y1)};
    const double fine = c[0] + c[1] + c[2] + c[3];
    if (std::fabs(fine - coarse) <= tolerance || depth >= 10) return fine;
    return adaptiveCubature(f, x0, xm, y0, ym, tolerance / 4, depth + 1, c[0]) +
           adaptiveCubature(f, xm, x1, y0, ym, tolerance / 4, depth + 1, c[1]) +
           adaptiveCubature(f, x0, xm, ym, y1, tolerance / 4, depth + 1, c[2]) +
           adaptiveCubature(f, xm, x1, ym, y1, tolerance / 4, depth + 1, c[3]);
}

struct ChiSquareSetup {
    int thetaCells = 20;
    int phiCells = 40;
    int sub = 2;  // initial integration rectangles per cell side
    int samples = 200000;
    double tolerance = 2e-6;  // absolute, in probability, per initial rectangle
};

// Chi-square test of the sampled directions of the smooth lobes against pdf(), on a
// (theta, phi) grid over the sphere. Delta and rejected samples go to one extra cell whose
// expected count is what pdf() leaves unaccounted for (1 - integral), so the test also
// checks that the smooth lobes carry exactly the probability pdf() claims.
inline ChiSquareResult chiSquareDirections(const Bsdf& bsdf, const Vec3& wo, uint64_t seed,
                                           const ChiSquareSetup& setup = {}) {
    const int nt = setup.thetaCells, np = setup.phiCells;
    std::vector<double> observed(nt * np + 1, 0.0), expected(nt * np + 1, 0.0);
    Pcg32 rng(seed, 11);
    for (int i = 0; i < setup.samples; ++i) {
        const float uLobe = rng.nextFloat();
        const Vec2 u = rng.next2D();
        const auto s = bsdf.sample(kQuery, wo, uLobe, u);
        if (!s || s->isDelta()) {
            observed[nt * np] += 1;
            continue;
        }
        const Vec3 w = normalize(s->wi);
        const float theta = safeAcos(w.z);
        float phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += kTwoPi;
        const int it = std::min(nt - 1, static_cast<int>(theta / kPi * float(nt)));
        const int ip = std::min(np - 1, static_cast<int>(phi / kTwoPi * float(np)));
        observed[it * np + ip] += 1;
    }
    // Adaptive 3x3 Gauss-Legendre cubature of pdf * sin(theta) over each cell, in double.
    // Gauss nodes avoid cell edges, where one-sided pdfs (e.g. at the horizon) would leak
    // into the neighbouring cell; the adaptivity resolves the pdf's jumps inside cells
    // (support boundaries such as the edge of the refraction cone).
    auto density = [&](double theta, double phi) {
        const Vec3 w(static_cast<float>(std::sin(theta) * std::cos(phi)),
                     static_cast<float>(std::sin(theta) * std::sin(phi)),
                     static_cast<float>(std::cos(theta)));
        return bsdf.pdf(kQuery, wo, w) * std::sin(theta);
    };
    double total = 0;
    for (int it = 0; it < nt; ++it) {
        for (int ip = 0; ip < np; ++ip) {
            const double ht = std::numbers::pi / nt / setup.sub,
                         hp = 2 * std::numbers::pi / np / setup.sub;
            double integral = 0;
            for (int a = 0; a < setup.sub; ++a) {
                for (int b = 0; b < setup.sub; ++b) {
                    const double t0 = std::numbers::pi * it / nt + a * ht,
                                 p0 = 2 * std::numbers::pi * ip / np + b * hp;
                    integral +=
                        adaptiveCubature(density, t0, t0 + ht, p0, p0 + hp, setup.tolerance, 0);
                }
            }
            expected[it * np + ip] = integral * setup.samples;
            total += integral;
        }
    }
    expected[nt * np] = std::max(0.0, 1.0 - total) * setup.samples;
    // The leftover cell's expectation comes from a difference of integrals: when it is only
    // integration round-off, do not let it stand as a zero-probability cell.
    if (expected[nt * np] < 1e-3 * setup.samples && observed[nt * np] == 0) expected[nt * np] = 0;
    return chiSquareTest(observed, expected);
}

// E[weight] per channel with standard errors. With `energyWeighted`, refraction samples are
// multiplied by eta^2 to undo the radiance compression, so the mean is the fraction of
// energy scattered.
struct ChannelMeans {
    MeanEstimate c[3];
};

inline ChannelMeans meanWeight(const Bsdf& bsdf, const Vec3& wo, int n, uint64_t seed,
                               bool energyWeighted = false) {
    std::vector<double> v[3];
    for (auto& x : v) x.reserve(n);
    Pcg32 rng(seed, 13);
    for (int i = 0; i < n; ++i) {
        const float uLobe = rng.nextFloat();
        const Vec2 u = rng.next2D();
        const auto s = bsdf.sample(kQuery, wo, uLobe, u);
        Rgb w;
        if (s) {
            w = s->weight;
            if (energyWeighted && (s->lobe & kLobeTransmission)) w *= s->eta * s->eta;
        }
        for (int c = 0; c < 3; ++c) v[c].push_back(w[c]);
    }
    ChannelMeans r;
    for (int c = 0; c < 3; ++c) r.c[c] = meanAndError(v[c]);
    return r;
}

// f(wo, wi) / |cos wi| == f(wi, wo) / |cos wo| for random reflection pairs.
inline void expectReciprocity(const Bsdf& bsdf, int n, uint64_t seed, bool bothHemispheres) {
    Pcg32 rng(seed, 17);
    int failures = 0, nonzero = 0;
    for (int i = 0; i < n && failures < 5; ++i) {
        Vec3 a = squareToUniformSphere(rng.next2D());
        Vec3 b = squareToUniformSphere(rng.next2D());
        // Reflection pairs: same hemisphere, the lower one only for two-sided models.
        const float side = bothHemispheres && rng.nextFloat() < 0.5f ? -1.0f : 1.0f;
        a.z = side * std::fabs(a.z);
        b.z = side * std::fabs(b.z);
        if (std::fabs(a.z) < 1e-3f || std::fabs(b.z) < 1e-3f) continue;
        const Rgb fab = bsdf.eval(kQuery, a, b) / std::fabs(b.z);
        const Rgb fba = bsdf.eval(kQuery, b, a) / std::fabs(a.z);
        if (!fab.isBlack()) ++nonzero;
        for (int c = 0; c < 3; ++c) {
            if (!relativelyClose(fab[c], fba[c], 2e-3, 1e-6)) {
                ++failures;
                ADD_FAILURE() << "f(a,b) " << fab[c] << " vs f(b,a) " << fba[c] << " at a.z " << a.z
                              << ", b.z " << b.z;
                break;
            }
        }
    }
    EXPECT_GT(nonzero, n / 10) << "reciprocity test saw almost only zeros";
}

// eval, pdf and sample stay finite and non-negative for awkward directions.
inline void expectFiniteEverywhere(const Bsdf& bsdf, uint64_t seed) {
    const Vec3 dirs[] = {Vec3(0, 0, 1),
                         Vec3(0, 0, -1),
                         normalize(Vec3(1, 0, 1e-6f)),
                         normalize(Vec3(1, 0, -1e-6f)),
                         normalize(Vec3(0.3f, -1, 1e-4f)),
                         Vec3(1, 0, 0),
                         normalize(Vec3(1e-7f, 0, 1)),
                         directionDeg(89.99f, 30)};
    Pcg32 rng(seed, 19);
    for (const Vec3& wo : dirs) {
        for (const Vec3& wi : dirs) {
            const Rgb f = bsdf.eval(kQuery, wo, wi);
            const float p = bsdf.pdf(kQuery, wo, wi);
            EXPECT_TRUE(f.isFinite() && f.r >= 0 && f.g >= 0 && f.b >= 0)
                << "eval at wo.z " << wo.z << " wi.z " << wi.z;
            EXPECT_TRUE(std::isfinite(p) && p >= 0) << "pdf at wo.z " << wo.z << " wi.z " << wi.z;
        }
        for (int i = 0; i < 2000; ++i) {
            const float uLobe = rng.nextFloat();
            Vec2 u = rng.next2D();
            if (i == 0) u = Vec2(0, 0);
            if (i == 1) u = Vec2(kOneMinusEpsilon, kOneMinusEpsilon);
            const auto s = bsdf.sample(kQuery, wo, uLobe, u);
            if (!s) continue;
            ASSERT_TRUE(s->weight.isFinite()) << "weight at wo.z " << wo.z;
            ASSERT_TRUE(std::isfinite(s->pdf) && s->pdf > 0) << "pdf at wo.z " << wo.z;
            ASSERT_TRUE(isFinite(s->wi) && std::fabs(length(s->wi) - 1) < 1e-3f)
                << "wi at wo.z " << wo.z;
            ASSERT_TRUE(s->weight.r >= 0 && s->weight.g >= 0 && s->weight.b >= 0);
        }
    }
}

}  // namespace ears::test
