// Reconstruction filters by filter importance sampling: the shapes Mitsuba 3 defines, a
// chi-square test of the sampled offsets against the sampler's declared density, and
// z-tests that the weighted offsets reproduce the filter's moments (E[w g] = integral of
// f g / integral of f, the quadrature done on f itself, not on the sampling table).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "scene/pixel_filter.h"
#include "support/statistics.h"

namespace ears {
namespace {

std::vector<FilterSettings> allFilters() {
    std::vector<FilterSettings> out;
    for (const std::string& type : PixelFilter::knownTypes()) {
        FilterSettings f;
        f.type = type;
        if (type == "tent") f.radius = 1.5f;
        out.push_back(f);
    }
    FilterSettings narrow;
    narrow.type = "gaussian";
    narrow.stddev = 0.25f;
    out.push_back(narrow);
    FilterSettings twoLobes;
    twoLobes.type = "lanczos";
    twoLobes.lobes = 2;
    out.push_back(twoLobes);
    return out;
}

// Integral of f(x) g(x) over the support by the midpoint rule on a fine grid.
double integrate(const PixelFilter& f, const std::function<double(double)>& g) {
    const int n = 200000;
    const double r = f.radius(), h = 2 * r / n;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double x = -r + (i + 0.5) * h;
        sum += f.eval(x) * g(x);
    }
    return sum * h;
}

TEST(PixelFilter, ShapesFollowMitsuba3) {
    const double pi = 3.14159265358979323846;
    FilterSettings s;
    s.type = "gaussian";
    const PixelFilter g(s);
    EXPECT_FLOAT_EQ(g.radius(), 2.0f);
    EXPECT_NEAR(g.eval(0), 1 - std::exp(-8.0), 1e-12);
    EXPECT_NEAR(g.eval(0.5), std::exp(-0.5) - std::exp(-8.0), 1e-12);
    EXPECT_EQ(g.eval(2.5), 0);
    s.type = "mitchell";
    const PixelFilter m(s);
    EXPECT_NEAR(m.eval(0), (6 - 2.0 / 3) / 6, 1e-6);  // B and C are floats
    EXPECT_LT(m.eval(1.5), 0);                        // the negative lobe
    EXPECT_EQ(m.eval(2.0), 0);
    s.type = "lanczos";
    const PixelFilter l(s);
    EXPECT_FLOAT_EQ(l.radius(), 3.0f);
    EXPECT_NEAR(l.eval(0), 1, 1e-12);
    EXPECT_NEAR(l.eval(1), 0, 1e-9);
    EXPECT_NEAR(l.eval(0.5), std::sin(pi / 2) * std::sin(pi / 6) / (pi / 2 * pi / 6), 1e-9);
    s.type = "tent";
    s.radius = 2;
    EXPECT_NEAR(PixelFilter(s).eval(1), 0.5, 1e-12);
    s.type = "box";
    const PixelFilter box(s);
    const FilterSample b = box.sample(Vec2(0.25f, 0.875f));
    EXPECT_FLOAT_EQ(b.offset.x, -0.25f);
    EXPECT_FLOAT_EQ(b.offset.y, 0.375f);
    EXPECT_EQ(b.weight, 1.0f);
    s.type = "hann";
    EXPECT_THROW(PixelFilter{s}, std::invalid_argument);
    s.type = "gaussian";
    s.stddev = 0;
    EXPECT_THROW(PixelFilter{s}, std::invalid_argument);
}

TEST(PixelFilter, ChiSquareOfOffsetsAgainstTheSamplingDensity) {
    const auto filters = allFilters();
    const double level = test::sidakLevel(1e-4, 2.0 * double(filters.size()));
    const int bins = 40, n = 200000;
    for (const FilterSettings& s : filters) {
        const PixelFilter f(s);
        const double r = f.radius(), h = 2 * r / bins;
        std::vector<double> expected(bins, 0);
        for (int b = 0; b < bins; ++b)
            for (int k = 0; k < 400; ++k) expected[b] += f.axisPdf(-r + h * (b + (k + 0.5) / 400));
        for (double& e : expected) e *= h / 400 * n;
        Pcg32 rng(31, 7);
        std::vector<double> ox(bins, 0), oy(bins, 0);
        for (int i = 0; i < n; ++i) {
            const FilterSample fs = f.sample(rng.next2D());
            ASSERT_LE(std::fabs(fs.offset.x), r);
            ASSERT_LE(std::fabs(fs.offset.y), r);
            ox[std::clamp(int((fs.offset.x + r) / h), 0, bins - 1)] += 1;
            oy[std::clamp(int((fs.offset.y + r) / h), 0, bins - 1)] += 1;
        }
        const test::ChiSquareResult rx = test::chiSquareTest(ox, expected);
        const test::ChiSquareResult ry = test::chiSquareTest(oy, expected);
        EXPECT_GT(rx.pValue, level) << s.type << " x: " << rx.message;
        EXPECT_GT(ry.pValue, level) << s.type << " y: " << ry.message;
    }
}

TEST(PixelFilter, WeightedOffsetsReproduceTheFiltersMoments) {
    const auto filters = allFilters();
    struct Moment {
        const char* name;
        std::function<double(double, double)> g;  // of (x, y)
        std::function<double(double)> gx, gy;     // separable factors for the reference
    };
    const std::vector<Moment> moments = {
        {"1", [](double, double) { return 1.0; }, [](double) { return 1.0; },
         [](double) { return 1.0; }},
        {"x^2", [](double x, double) { return x * x; }, [](double x) { return x * x; },
         [](double) { return 1.0; }},
        {"step x > 0.3 times y^2", [](double x, double y) { return (x > 0.3) * y * y; },
         [](double x) { return x > 0.3 ? 1.0 : 0.0; }, [](double y) { return y * y; }},
    };
    const double level = test::sidakLevel(1e-4, double(filters.size() * moments.size()));
    for (const FilterSettings& s : filters) {
        const PixelFilter f(s);
        const double norm = integrate(f, [](double) { return 1.0; });
        for (const Moment& m : moments) {
            const double expected = integrate(f, m.gx) * integrate(f, m.gy) / (norm * norm);
            Pcg32 rng(3, 11);
            std::vector<double> values;
            for (int i = 0; i < 200000; ++i) {
                const FilterSample fs = f.sample(rng.next2D());
                values.push_back(fs.weight * m.g(fs.offset.x, fs.offset.y));
            }
            const test::MeanEstimate e = test::meanAndError(values);
            const double se = std::max(e.standardError, 1e-7);
            EXPECT_GT(test::twoSidedNormalP((e.mean - expected) / se), level)
                << s.type << " moment " << m.name << ": " << e.mean << " expected " << expected
                << " +- " << se;
        }
    }
}

}  // namespace
}  // namespace ears
