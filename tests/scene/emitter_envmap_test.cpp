// Environment map: Mitsuba 3's lat-long axis convention, bilinear texel lookup, and
// importance sampling (density vs pdfEscaped, distribution vs luminance x solid angle,
// normalization, unbiased irradiance). Maps are written to EXR and read back, so the
// file path used by scenes is exercised too.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/frame.h"
#include "core/image.h"
#include "core/rng.h"
#include "core/transform.h"
#include "core/warp.h"
#include "scene/emitters/envmap_emitter.h"
#include "support/statistics.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

// Mitsuba 3's convention restated independently of the emitter: (u, v) -> local direction.
Vec3 mitsubaDirection(double u, double v) {
    const double phi = 2 * M_PI * u, theta = M_PI * v;
    return Vec3(float(std::sin(phi) * std::sin(theta)), float(std::cos(theta)),
                float(-std::cos(phi) * std::sin(theta)));
}

class EnvMapTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("ears_envmap_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    // Round-trips the image through an EXR file, as a scene's envmap would be loaded.
    EnvMapEmitter load(const Image& image, float scale = 1.0f,
                       const Transform& toWorld = Transform()) {
        const std::string path = (dir_ / "map.exr").string();
        writeExr(path, image);
        return EnvMapEmitter(readImage(path), scale, toWorld);
    }
    fs::path dir_;
};

// An 8 x 5 map with values spread over two orders of magnitude and a black patch.
Image randomMap() {
    Image img(8, 5);
    Pcg32 rng(99, 1);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const float base = std::exp(4.0f * rng.nextFloat() - 2.0f);
            img.at(x, y) = Rgb(base, base * rng.nextFloat(), base * 0.5f);
        }
    img.at(3, 2) = img.at(4, 2) = img.at(3, 3) = img.at(4, 3) = Rgb(0.0f);
    return img;
}

const Transform& someRotation() {
    static const Transform t = Transform::rotate(Vec3(1, 2, 3), 40.0f);
    return t;
}

TEST_F(EnvMapTest, AxisConventionAndBilinearLookup) {
    Image img(4, 3);
    const Rgb equator[4] = {Rgb(1, 0, 0), Rgb(0, 1, 0), Rgb(0, 0, 1), Rgb(1, 1, 0)};
    for (int x = 0; x < 4; ++x) {
        img.at(x, 0) = Rgb(5.0f);  // +y pole (top row)
        img.at(x, 1) = equator[x];
        img.at(x, 2) = Rgb(7.0f);  // -y pole (bottom row)
    }
    const EnvMapEmitter env = load(img, 2.0f);
    const float s = std::sqrt(0.5f);
    auto expectRgb = [&](const Vec3& d, const Rgb& expected) {
        const Rgb got = env.radianceEscaped(d);
        const Rgb want = expected * 2.0f;  // scale
        EXPECT_NEAR(got.r, want.r, 1e-4f) << d.x << " " << d.y << " " << d.z;
        EXPECT_NEAR(got.g, want.g, 1e-4f) << d.x << " " << d.y << " " << d.z;
        EXPECT_NEAR(got.b, want.b, 1e-4f) << d.x << " " << d.y << " " << d.z;
    };
    // Texel centres on the equator: pixel x sits at u = (x + 0.5) / 4.
    expectRgb(Vec3(s, 0, -s), equator[0]);
    expectRgb(Vec3(s, 0, s), equator[1]);
    expectRgb(Vec3(-s, 0, s), equator[2]);
    expectRgb(Vec3(-s, 0, -s), equator[3]);
    // Axis directions fall halfway between texels: -z is u = 0 (the seam), +x is u = 1/4,
    // +z the image centre u = 1/2, -x is u = 3/4.
    expectRgb(Vec3(0, 0, -1), (equator[3] + equator[0]) * 0.5f);
    expectRgb(Vec3(1, 0, 0), (equator[0] + equator[1]) * 0.5f);
    expectRgb(Vec3(0, 0, 1), (equator[1] + equator[2]) * 0.5f);
    expectRgb(Vec3(-1, 0, 0), (equator[2] + equator[3]) * 0.5f);
    // Rows: the first row is +y, the last -y, and v = y / (H - 1).
    expectRgb(Vec3(0, 1, 0), Rgb(5.0f));
    expectRgb(Vec3(0, -1, 0), Rgb(7.0f));
    expectRgb(Vec3(0.5f, s, -0.5f), (Rgb(5.0f) + equator[0]) * 0.5f);  // theta = 45 deg
    expectRgb(Vec3(0.5f, -s, 0.5f), (Rgb(7.0f) + equator[1]) * 0.5f);  // theta = 135 deg
    // Unnormalized and degenerate directions.
    expectRgb(Vec3(3 * s, 0, 3 * s), equator[1]);
    EXPECT_EQ(env.radianceEscaped(Vec3(0.0f)), Rgb(0.0f));
}

TEST_F(EnvMapTest, ToWorldRotatesTheMap) {
    Image img(4, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) img.at(x, y) = Rgb(float(x + 1), float(y), 0);
    // Right-handed 90 degree rotation about +y maps local (a, 0, c) to world (c, 0, -a).
    const EnvMapEmitter env = load(img, 1.0f, Transform::rotate(Vec3(0, 1, 0), 90.0f));
    const float s = std::sqrt(0.5f);
    const Rgb got = env.radianceEscaped(Vec3(-s, 0, -s));  // local (s, 0, -s): pixel (0, 1)
    EXPECT_NEAR(got.r, 1.0f, 1e-4f);
    EXPECT_NEAR(got.g, 1.0f, 1e-4f);
    const Rgb got2 = env.radianceEscaped(Vec3(s, 0, -s));  // local (s, 0, s): pixel (1, 1)
    EXPECT_NEAR(got2.r, 2.0f, 1e-4f);
}

TEST_F(EnvMapTest, TexelCentresForEveryPixel) {
    const Image img = randomMap();
    const EnvMapEmitter env = load(img);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            if (y == 0 || y == img.height() - 1) continue;  // poles average the whole row
            const Vec3 d =
                mitsubaDirection((x + 0.5) / img.width(), double(y) / (img.height() - 1));
            const Rgb got = env.radianceEscaped(d), want = img.at(x, y);
            EXPECT_NEAR(got.r, want.r, 1e-4f * (1 + want.r)) << x << "," << y;
            EXPECT_NEAR(got.g, want.g, 1e-4f * (1 + want.g)) << x << "," << y;
            EXPECT_NEAR(got.b, want.b, 1e-4f * (1 + want.b)) << x << "," << y;
        }
}

TEST_F(EnvMapTest, SamplePdfAndRadianceMatchEscapedQueries) {
    EnvMapEmitter env = load(randomMap(), 1.5f, someRotation());
    env.preprocess(Vec3(1, 0, 0), 3.0f);
    EXPECT_TRUE(env.isInfinite());
    EXPECT_FALSE(env.isDelta());
    const Vec3 ref(0.2f, 0.1f, -0.3f);
    Pcg32 rng(17, 4);
    for (int i = 0; i < 20000; ++i) {
        const auto s = env.sample(ref, rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_FALSE(s->delta);
        EXPECT_TRUE(std::isinf(s->dist));
        EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
        EXPECT_GT(length(s->p - Vec3(1, 0, 0)), 3.0f);
        const float pdf = env.pdfEscaped(ref, s->wi);
        EXPECT_NEAR(pdf, s->pdf, 1e-3f * s->pdf);
        const Rgb L = env.radianceEscaped(s->wi);
        EXPECT_NEAR(L.r, s->radiance.r, 1e-3f * (1 + L.r));
        EXPECT_NEAR(L.g, s->radiance.g, 1e-3f * (1 + L.g));
        EXPECT_NEAR(L.b, s->radiance.b, 1e-3f * (1 + L.b));
        EXPECT_GT(s->pdf, 0.0f);
    }
}

// Grid cell of a local direction, from the convention restated here.
struct CellCoord {
    int col, row;
    float fracS, fracCos;  // position inside the cell: in s, and in cos(theta) from the top
};

CellCoord cellOf(const Vec3& local, int w, int h) {
    double u = std::atan2(double(local.x), -double(local.z)) / (2 * M_PI);
    double s = u * w - 0.5;
    s -= std::floor(s / w) * w;
    const double theta = std::acos(std::clamp(double(local.y), -1.0, 1.0));
    const int row = std::min(h - 2, int(theta / M_PI * (h - 1)));
    const int col = std::min(w - 1, int(s));
    const double c0 = std::cos(M_PI * row / (h - 1)), c1 = std::cos(M_PI * (row + 1) / (h - 1));
    return {col, row, float(s - col), float((c0 - local.y) / (c0 - c1))};
}

// The sampled cells follow the map: P(cell) ~ mean corner luminance x cell solid angle.
TEST_F(EnvMapTest, SampledCellsFollowLuminanceTimesSolidAngle) {
    const Image img = randomMap();
    const EnvMapEmitter env = load(img, 1.0f, someRotation());
    const int w = img.width(), h = img.height(), n = 200000;
    std::vector<double> expected(size_t(w * (h - 1))), observed(expected.size(), 0.0);
    double total = 0;
    for (int y = 0; y + 1 < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double lum =
                0.25 * (img.at(x, y).luminance() + img.at((x + 1) % w, y).luminance() +
                        img.at(x, y + 1).luminance() + img.at((x + 1) % w, y + 1).luminance());
            const double solidAngle =
                std::cos(M_PI * y / (h - 1)) - std::cos(M_PI * (y + 1) / (h - 1));
            expected[size_t(y * w + x)] = lum * solidAngle;
            total += lum * solidAngle;
        }
    for (double& e : expected) e *= n / total;
    const Transform toLocal = someRotation().inverse();
    Pcg32 rng(23, 8);
    for (int i = 0; i < n; ++i) {
        const auto s = env.sample(Vec3(0.0f), rng.next2D());
        ASSERT_TRUE(s);
        const CellCoord c = cellOf(normalize(toLocal.applyVector(s->wi)), w, h);
        observed[size_t(c.row * w + c.col)] += 1;
    }
    const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
}

// Sample density vs pdfEscaped: each cell split 3 x 3 (in s and in cos(theta)); expected
// counts integrate pdfEscaped over each sub-bin (midpoint rule on bins aligned with the
// cells, exact for a density that is constant on cells).
TEST_F(EnvMapTest, SampleDensityMatchesPdfEscaped) {
    const Image img = randomMap();
    const EnvMapEmitter env = load(img, 1.0f, someRotation());
    const int w = img.width(), h = img.height(), k = 3, m = 4, n = 300000;
    const size_t bins = size_t(w * (h - 1) * k * k);
    std::vector<double> expected(bins, 0.0), observed(bins, 0.0);
    auto binIndex = [&](int row, int col, int is, int ic) {
        return size_t(((row * w + col) * k + is) * k + ic);
    };
    for (int row = 0; row + 1 < h; ++row) {
        const double c0 = std::cos(M_PI * row / (h - 1)), c1 = std::cos(M_PI * (row + 1) / (h - 1));
        for (int col = 0; col < w; ++col)
            for (int is = 0; is < k; ++is)
                for (int ic = 0; ic < k; ++ic) {
                    double integral = 0;
                    for (int a = 0; a < m; ++a)
                        for (int b = 0; b < m; ++b) {
                            const double sCoord = col + (is + (a + 0.5) / m) / k;
                            const double cosT = c0 + (c1 - c0) * (ic + (b + 0.5) / m) / k;
                            const double u = (sCoord + 0.5) / w, v = std::acos(cosT) / M_PI;
                            const Vec3 world = someRotation().applyVector(mitsubaDirection(u, v));
                            integral += env.pdfEscaped(Vec3(0.0f), world);
                        }
                    const double dOmega = (2 * M_PI / w) / k * (c0 - c1) / k;
                    expected[binIndex(row, col, is, ic)] = n * integral / (m * m) * dOmega;
                }
    }
    const Transform toLocal = someRotation().inverse();
    Pcg32 rng(31, 6);
    for (int i = 0; i < n; ++i) {
        const auto s = env.sample(Vec3(0.0f), rng.next2D());
        ASSERT_TRUE(s);
        const CellCoord c = cellOf(normalize(toLocal.applyVector(s->wi)), w, h);
        const int is = std::clamp(int(c.fracS * k), 0, k - 1);
        const int ic = std::clamp(int(c.fracCos * k), 0, k - 1);
        observed[binIndex(c.row, c.col, is, ic)] += 1;
    }
    const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
}

// pdfEscaped integrates to one over the sphere: an aligned quadrature (exact up to float
// rounding) and, independently of the cell layout, a uniform Monte Carlo estimate.
TEST_F(EnvMapTest, PdfIntegratesToOne) {
    const Image img = randomMap();
    const EnvMapEmitter env = load(img);
    const int w = img.width(), h = img.height(), m = 8;
    double integral = 0;
    for (int row = 0; row + 1 < h; ++row) {
        const double c0 = std::cos(M_PI * row / (h - 1)), c1 = std::cos(M_PI * (row + 1) / (h - 1));
        for (int i = 0; i < w * m; ++i)
            for (int j = 0; j < m; ++j) {
                const double u = ((i + 0.5) / m + 0.5) / w;
                const double cosT = c0 + (c1 - c0) * (j + 0.5) / m;
                integral +=
                    env.pdfEscaped(Vec3(0.0f), mitsubaDirection(u, std::acos(cosT) / M_PI)) *
                    (2 * M_PI / (w * m)) * (c0 - c1) / m;
            }
    }
    EXPECT_NEAR(integral, 1.0, 1e-4);

    const EnvMapEmitter rotated = load(img, 1.0f, someRotation());
    Pcg32 rng(41, 2);
    std::vector<double> values;
    for (int i = 0; i < 200000; ++i)
        values.push_back(rotated.pdfEscaped(Vec3(0.0f), squareToUniformSphere(rng.next2D())) /
                         uniformSpherePdf());
    const test::MeanEstimate est = test::meanAndError(values);
    EXPECT_GT(test::twoSidedNormalP((est.mean - 1.0) / est.standardError), 1e-4)
        << est.mean << " +- " << est.standardError;
}

// Irradiance on a plane: the importance-sampled estimate against a fine deterministic
// quadrature of radianceEscaped x cos over the hemisphere.
TEST_F(EnvMapTest, IrradianceMatchesQuadrature) {
    const EnvMapEmitter env = load(randomMap(), 1.0f, someRotation());
    const Vec3 normal = normalize(Vec3(0.3f, 1, -0.2f));
    const Frame frame = Frame::fromNormal(normal);
    const int nt = 400, np = 800;
    double quadrature = 0;
    for (int i = 0; i < nt; ++i) {
        const double theta = (i + 0.5) / nt * (M_PI / 2);
        for (int j = 0; j < np; ++j) {
            const double phi = (j + 0.5) / np * 2 * M_PI;
            const Vec3 local(float(std::sin(theta) * std::cos(phi)),
                             float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
            quadrature += env.radianceEscaped(frame.toWorld(local)).g * std::cos(theta) *
                          std::sin(theta) * (M_PI / 2 / nt) * (2 * M_PI / np);
        }
    }
    Pcg32 rng(77, 3);
    std::vector<double> values;
    for (int i = 0; i < 100000; ++i) {
        const auto s = env.sample(Vec3(0.0f), rng.next2D());
        values.push_back(s ? s->radiance.g * std::max(0.0f, dot(normal, s->wi)) / s->pdf : 0);
    }
    const test::MeanEstimate est = test::meanAndError(values);
    // The quadrature's own error (~1e-5 relative) is far below the Monte Carlo error.
    EXPECT_GT(test::twoSidedNormalP((est.mean - quadrature) / est.standardError), 1e-4)
        << est.mean << " +- " << est.standardError << " vs " << quadrature;
}

TEST_F(EnvMapTest, BlackMapHasNoSamples) {
    const EnvMapEmitter env = load(Image(6, 4));
    EXPECT_FALSE(env.sample(Vec3(0.0f), Vec2(0.5f, 0.5f)));
    EXPECT_EQ(env.pdfEscaped(Vec3(0.0f), Vec3(0, 1, 0)), 0.0f);
    EXPECT_EQ(env.power(), 0.0f);
}

TEST_F(EnvMapTest, TooSmallImageIsAnInputError) {
    EXPECT_THROW(EnvMapEmitter(Image(4, 1), 1.0f, Transform()), InputError);
    EXPECT_THROW(EnvMapEmitter(Image(), 1.0f, Transform()), InputError);
}

// Mitsuba 3's test scenes light with museum.exr: check normalization and unbiasedness on
// a real high-dynamic-range map (importance sampled vs uniform estimate of irradiance).
TEST_F(EnvMapTest, MuseumMapFromSharedScenes) {
    const std::string path =
        std::string(EARS_SHARED_DIR) + "/scenes/mitsuba3/common/textures/museum.exr";
    if (!fs::exists(path)) GTEST_SKIP() << "shared scenes not found: " << path;
    EnvMapEmitter env(readImage(path), 1.0f, Transform());
    env.preprocess(Vec3(0.0f), 1.0f);
    EXPECT_TRUE(std::isfinite(env.power()));
    EXPECT_GT(env.power(), 0.0f);
    const Vec3 normal = normalize(Vec3(0.2f, 1, 0.1f));
    Pcg32 rng(5, 55);
    std::vector<double> pdfRatio, importance, uniform;
    const int n = 100000;
    int mismatches = 0;
    for (int i = 0; i < n; ++i) {
        const Vec3 d = squareToUniformSphere(rng.next2D());
        pdfRatio.push_back(env.pdfEscaped(Vec3(0.0f), d) / uniformSpherePdf());
        uniform.push_back(env.radianceEscaped(d).luminance() * std::max(0.0f, dot(normal, d)) /
                          uniformSpherePdf());
        const auto s = env.sample(Vec3(0.0f), rng.next2D());
        ASSERT_TRUE(s);
        ASSERT_TRUE(s->radiance.isFinite());
        // A float direction resolves a cell boundary only to ~1e-7 rad, so on a wide map a
        // few samples generated next to a boundary are looked up in the neighbouring cell.
        if (std::fabs(env.pdfEscaped(Vec3(0.0f), s->wi) - s->pdf) > 1e-3f * s->pdf) ++mismatches;
        importance.push_back(s->radiance.luminance() * std::max(0.0f, dot(normal, s->wi)) / s->pdf);
    }
    EXPECT_LE(mismatches, n / 1000) << "sample() pdf != pdfEscaped for " << mismatches;
    std::cout << "museum: " << env.width() << " x " << env.height() << ", " << mismatches
              << " boundary mismatches in " << n << " samples\n";
    const test::MeanEstimate p = test::meanAndError(pdfRatio);
    EXPECT_GT(test::twoSidedNormalP((p.mean - 1.0) / p.standardError), 1e-4)
        << p.mean << " +- " << p.standardError;
    const test::MeanEstimate a = test::meanAndError(importance), b = test::meanAndError(uniform);
    const double z = (a.mean - b.mean) / std::hypot(a.standardError, b.standardError);
    EXPECT_GT(test::twoSidedNormalP(z), 1e-4)
        << a.mean << " +- " << a.standardError << " vs " << b.mean << " +- " << b.standardError;
    EXPECT_LT(a.standardError, b.standardError);  // importance sampling helps
}

}  // namespace
}  // namespace ears
