// Helpers for render tests: load an inline scene, render it, and compare pixels with an
// analytic value by a per-pixel z-test at a Sidak-corrected level.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "render/render_session.h"
#include "render/render_stats.h"
#include "render/shadow_roulette.h"
#include "scene/loader.h"
#include "support/statistics.h"

namespace ears::test {

inline std::unique_ptr<Scene> sceneFromXml(const std::string& xml,
                                           const std::map<std::string, std::string>& defines = {}) {
    LoadOptions options;
    options.defines = defines;
    return loadSceneFromString(xml, ".", options, "<test scene>");
}

inline SessionResult renderScene(const Scene& scene, int spp, const std::string& rrs = "",
                                 uint64_t seed = 1) {
    SessionOptions options;
    options.spp = spp;
    if (!rrs.empty()) options.rrs = rrs;
    options.seed = seed;
    return runRenderSession(scene, options, nullptr);
}

// Every pixel-channel's mean must agree with `expected` (per channel) given its sample
// variance; the level is Sidak-corrected over all pixel-channels so that a correct
// renderer fails with probability `alpha` in total.
inline void expectPixelsMatch(const Film& film, const Rgb& expected, double alpha = 1e-3) {
    const Image mean = film.mean();
    const Image var = film.sampleVariance();
    const double tests = 3.0 * film.width() * film.height();
    const double level = sidakLevel(alpha, tests);
    int failures = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const double m = mean.at(x, y)[c];
                ASSERT_TRUE(std::isfinite(m)) << "pixel " << x << "," << y << " is not finite";
                const double n = double(film.sampleCount(x, y));
                // Floor: a sample is computed in single precision (relative error ~1e-5
                // after a few dozen operations), which matters when the variance is zero.
                const double floatFloor = 1e-4 * std::fabs(expected[c]);
                const double se = std::max(std::sqrt(double(var.at(x, y)[c]) / n), floatFloor);
                const double p = twoSidedNormalP((m - expected[c]) / se);
                if (p < level && failures++ < 5)
                    ADD_FAILURE() << "pixel (" << x << "," << y << ") channel " << c << ": mean "
                                  << m << " expected " << expected[c] << " (standard error " << se
                                  << ", p = " << p << ", level " << level << ")";
            }
    EXPECT_EQ(failures, 0);
}

// Two renders of the same image by independent estimators (or seeds) must agree: a
// two-sample z-test on the means of `block` x `block` pixel blocks (1: every pixel) per
// channel, with both films' sample variances, Sidak-corrected over all block-channels.
// Blocks pool samples where one estimator finds the light only rarely: a pixel mean over a
// few rare, bright hits is far from normal, a block mean over many more is close to it.
// Returns the number of disagreements.
inline int expectFilmsAgree(const Film& a, const Film& b, const std::string& what, int block = 1,
                            double alpha = 1e-3) {
    const Image ma = a.mean(), mb = b.mean();
    const Image va = a.sampleVariance(), vb = b.sampleVariance();
    const int bw = (a.width() + block - 1) / block, bh = (a.height() + block - 1) / block;
    const double level = sidakLevel(alpha, 3.0 * bw * bh);
    int failures = 0;
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx)
            for (int c = 0; c < 3; ++c) {
                double m1 = 0, m2 = 0, var = 0;
                int pixels = 0;
                for (int y = by * block; y < std::min(a.height(), (by + 1) * block); ++y)
                    for (int x = bx * block; x < std::min(a.width(), (bx + 1) * block); ++x) {
                        m1 += ma.at(x, y)[c];
                        m2 += mb.at(x, y)[c];
                        var += double(va.at(x, y)[c]) / double(a.sampleCount(x, y)) +
                               double(vb.at(x, y)[c]) / double(b.sampleCount(x, y));
                        ++pixels;
                    }
                m1 /= pixels;
                m2 /= pixels;
                const double se = std::sqrt(var) / pixels;
                // Identical zero blocks (nothing lit) agree; one zero against a lit block
                // with no variance at all does not.
                const double p = se > 0 ? twoSidedNormalP((m1 - m2) / se) : (m1 == m2 ? 1 : 0);
                if (p < level && failures++ < 5)
                    ADD_FAILURE() << what << ": block (" << bx << "," << by << ") of " << block
                                  << "x" << block << " px, channel " << c << ": " << m1
                                  << " against " << m2 << " (standard error " << se << ", p = " << p
                                  << ")";
            }
    EXPECT_EQ(failures, 0) << what;
    return failures;
}

// Per-channel mean and variance of independent RGB samples (e.g. one light sample each).
class RgbSampleStatistics {
public:
    void add(const Rgb& value) {
        for (int c = 0; c < 3; ++c) {
            sum_[c] += value[c];
            sumSq_[c] += double(value[c]) * value[c];
        }
        ++count_;
    }
    double mean(int c) const { return sum_[c] / double(count_); }
    double variance(int c) const {
        return std::max(0.0, sumSq_[c] / double(count_) - sqr(mean(c)));
    }
    double average() const { return (mean(0) + mean(1) + mean(2)) / 3.0; }
    int64_t count() const { return count_; }

private:
    static double sqr(double x) { return x * x; }
    double sum_[3] = {0, 0, 0}, sumSq_[3] = {0, 0, 0};
    int64_t count_ = 0;
};

// Two independent estimates of the same per-channel means agree: a two-sample z-test per
// channel at `level` (already corrected for the tests the caller makes).
inline void expectMeansAgree(const RgbSampleStatistics& a, const RgbSampleStatistics& b,
                             double level) {
    for (int c = 0; c < 3; ++c) {
        const double se =
            std::sqrt(a.variance(c) / double(a.count()) + b.variance(c) / double(b.count()));
        const double z = (a.mean(c) - b.mean(c)) / se;
        EXPECT_GT(twoSidedNormalP(z), level)
            << "channel " << c << ": " << a.mean(c) << " against " << b.mean(c);
    }
}

// One light sample's estimates over many draws, and what the draws counted.
struct LightSampleMean {
    RgbSampleStatistics stats;
    RenderCounters counters;
};

// The pixel-relative roulette of light samples (the ADRRS window's edge) against the
// estimate without it, `plain`, at two pixel scales: the mean light sample worth a
// hundredth of the pixel (most samples are rouletted before they are traced) and three
// times it. `sample(rule, seed)` draws the estimates under a rule; their means must agree
// with plain's (z-test per channel, Sidak-corrected over both scales), and
// `check(dim, result)` adds the caller's expectations for each scale.
template <class Sample, class Check>
void expectPixelRelativeRouletteKeepsTheMean(const LightSampleMean& plain, Sample&& sample,
                                             Check&& check) {
    ASSERT_GT(plain.stats.average(), 0.0);
    const std::vector<float> worth = {0.01f, 3.0f};
    const double level = sidakLevel(1e-3, 3.0 * double(worth.size()));
    for (size_t k = 0; k < worth.size(); ++k) {
        SCOPED_TRACE("mean light sample worth " + std::to_string(worth[k]) + " of the pixel");
        ShadowRoulette rule;
        rule.edge = 1.0f / 3.0f;
        rule.relativeScale = Rgb(float(worth[k] / plain.stats.average()));
        const LightSampleMean rouletted = sample(rule, uint64_t(2 + k));
        expectMeansAgree(rouletted.stats, plain.stats, level);
        check(k == 0, rouletted);
    }
}

}  // namespace ears::test
