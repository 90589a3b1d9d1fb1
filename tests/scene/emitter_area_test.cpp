// Area emitter: sampling through the bound shape, one-sided emission, pdf consistency
// and the irradiance from a uniform square light.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "scene/emitters/area_emitter.h"
#include "scene/interaction.h"
#include "scene/shape.h"
#include "support/statistics.h"

namespace ears {
namespace {

// An axis-aligned square in the plane z = height, with exact uniform area sampling. Test
// only: it lets the emitter be checked without Embree or the real shapes.
class TestSquare final : public Shape {
public:
    TestSquare(Vec3 center, float halfSize, bool facingDown)
        : center_(center), half_(halfSize), normal_(0, 0, facingDown ? -1.0f : 1.0f) {}

    unsigned addToEmbree(RTCDevice, RTCScene) const override { return 0; }
    void fillInteraction(const Ray&, float, unsigned, float, float,
                         SurfaceInteraction&) const override {}
    Bounds3 bounds() const override {
        Bounds3 b;
        b.expand(center_ - Vec3(half_, half_, 0));
        b.expand(center_ + Vec3(half_, half_, 0));
        return b;
    }
    float surfaceArea() const override { return 4 * half_ * half_; }

    std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const override {
        ShapeSample s;
        s.p = center_ + Vec3((2 * u.x - 1) * half_, (2 * u.y - 1) * half_, 0);
        s.n = normal_;
        s.uv = u;
        s.pdf = solidAnglePdf(ref, s.p);
        if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
        return s;
    }
    float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const override {
        return solidAnglePdf(ref, hit.p);
    }

    SurfaceInteraction hitAt(const Vec3& p, Vec2 uv) const {
        SurfaceInteraction si;
        si.p = p;
        si.ng = normal_;
        si.shading = Frame::fromNormal(normal_);
        si.uv = uv;
        si.shape = this;
        return si;
    }
    Vec3 corner(int i) const {
        const float sx = (i == 1 || i == 2) ? 1.0f : -1.0f;
        const float sy = (i >= 2) ? 1.0f : -1.0f;
        return center_ + Vec3(sx * half_, sy * half_, 0);
    }

private:
    float solidAnglePdf(const Vec3& ref, const Vec3& p) const {
        const Vec3 d = p - ref;
        const float dist2 = lengthSquared(d);
        const float cosLight = std::fabs(dot(normal_, d)) / std::sqrt(dist2);
        return dist2 / (surfaceArea() * cosLight);
    }

    Vec3 center_;
    float half_;
    Vec3 normal_;
};

// Irradiance at `p` (surface normal n) from a uniform Lambertian polygon of radiance L:
// Lambert's formula E = L / 2 * sum_i angle(v_i, v_i+1) * dot(n, unit(v_i x v_i+1)).
double polygonIrradiance(const std::vector<Vec3>& corners, const Vec3& p, const Vec3& n, double L) {
    double sum = 0;
    for (size_t i = 0; i < corners.size(); ++i) {
        const Vec3 a = normalize(corners[i] - p);
        const Vec3 b = normalize(corners[(i + 1) % corners.size()] - p);
        const double angle = std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0));
        sum += angle * dot(n, normalize(cross(a, b)));
    }
    return 0.5 * L * std::fabs(sum);
}

// A radiance texture that varies over the light, to check uv plumbing.
class RampTexture final : public Texture {
public:
    Rgb eval(Vec2 uv) const override { return Rgb(1 + 2 * uv.x, 1 + uv.y, 3); }
    Rgb mean() const override { return Rgb(2, 1.5f, 3); }
};

TEST(AreaEmitter, OneSidedRadiance) {
    TestSquare square(Vec3(0, 0, 1), 0.5f, /*facingDown=*/true);
    AreaEmitter light(std::make_shared<ConstantTexture>(Rgb(2, 3, 4)));
    light.setShape(&square);
    const SurfaceInteraction hit = square.hitAt(Vec3(0.1f, 0.2f, 1), Vec2(0.6f, 0.7f));
    EXPECT_EQ(light.radianceSurface(hit, normalize(Vec3(0.3f, 0, -1))), Rgb(2, 3, 4));
    EXPECT_EQ(light.radianceSurface(hit, normalize(Vec3(0.3f, 0, 1))), Rgb(0.0f));
    EXPECT_EQ(light.radianceSurface(hit, Vec3(1, 0, 0)), Rgb(0.0f));  // grazing
    EXPECT_FALSE(light.isDelta());
    EXPECT_FALSE(light.isInfinite());
    EXPECT_NEAR(light.power(), kPi * 1.0f * 3.0f, 1e-4f);
}

TEST(AreaEmitter, NoSamplesBehindTheLight) {
    TestSquare square(Vec3(0, 0, 1), 0.5f, /*facingDown=*/true);
    AreaEmitter light(std::make_shared<ConstantTexture>(Rgb(1.0f)));
    light.setShape(&square);
    Pcg32 rng(7, 1);
    for (int i = 0; i < 1000; ++i) EXPECT_FALSE(light.sample(Vec3(0.2f, 0, 3), rng.next2D()));
}

TEST(AreaEmitter, UnboundEmitterIsHarmless) {
    AreaEmitter light(std::make_shared<ConstantTexture>(Rgb(1.0f)));
    EXPECT_FALSE(light.sample(Vec3(0.0f), Vec2(0.5f, 0.5f)));
    EXPECT_EQ(light.power(), 0.0f);
}

TEST(AreaEmitter, SamplePdfMatchesPdfSurfaceAndRadianceMatchesTexture) {
    TestSquare square(Vec3(0.3f, -0.2f, 1), 0.5f, /*facingDown=*/true);
    auto texture = std::make_shared<RampTexture>();
    AreaEmitter light(texture);
    light.setShape(&square);
    const Vec3 ref(0, 0, 0);
    Pcg32 rng(42, 3);
    for (int i = 0; i < 5000; ++i) {
        const Vec2 u = rng.next2D();
        const auto s = light.sample(ref, u);
        ASSERT_TRUE(s);
        EXPECT_FALSE(s->delta);
        EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
        EXPECT_NEAR(length(s->p - ref), s->dist, 1e-5f * s->dist);
        // The square's sampler puts uv = u at the sampled point.
        const SurfaceInteraction hit = square.hitAt(s->p, u);
        EXPECT_NEAR(light.pdfSurface(ref, hit), s->pdf, 1e-3f * s->pdf);
        const Rgb expected = texture->eval(u);
        EXPECT_EQ(s->radiance, expected);
        EXPECT_EQ(light.radianceSurface(hit, -s->wi), expected);
    }
}

// E[L cos / pdf] must equal the analytic irradiance (Lambert's polygon formula).
TEST(AreaEmitter, IrradianceFromUniformSquareMatchesLambertFormula) {
    const Vec3 ref(0, 0, 0);
    struct Case {
        Vec3 center;
        float half;
        Vec3 normal;
    };
    const Case cases[] = {{Vec3(0, 0, 1), 0.5f, Vec3(0, 0, 1)},
                          {Vec3(0.7f, -0.4f, 0.8f), 0.3f, normalize(Vec3(0.3f, 0.1f, 1))},
                          {Vec3(0, 0, 0.25f), 2.0f, Vec3(0, 0, 1)}};
    const double alpha = test::sidakLevel(1e-4, 3);
    Pcg32 rng(1234, 5);
    for (const Case& c : cases) {
        TestSquare square(c.center, c.half, /*facingDown=*/true);
        AreaEmitter light(std::make_shared<ConstantTexture>(Rgb(1.5f)));
        light.setShape(&square);
        std::vector<double> values;
        const int n = 40000;
        for (int i = 0; i < n; ++i) {
            const auto s = light.sample(ref, rng.next2D());
            const double v = s ? s->radiance.r * std::max(0.0f, dot(c.normal, s->wi)) / s->pdf : 0;
            values.push_back(v);
        }
        std::vector<Vec3> corners;
        for (int i = 0; i < 4; ++i) corners.push_back(square.corner(i));
        const double expected = polygonIrradiance(corners, ref, c.normal, 1.5);
        const test::MeanEstimate m = test::meanAndError(values);
        const double z = (m.mean - expected) / std::max(m.standardError, 1e-12);
        EXPECT_GT(test::twoSidedNormalP(z), alpha)
            << "mean " << m.mean << " +- " << m.standardError << ", expected " << expected;
    }
}

// Sanity check of the reference formula itself: a huge square at small height gives the
// irradiance of an infinite plane, pi L.
TEST(AreaEmitter, LambertFormulaLimit) {
    std::vector<Vec3> corners = {Vec3(-1e3f, -1e3f, 1), Vec3(1e3f, -1e3f, 1), Vec3(1e3f, 1e3f, 1),
                                 Vec3(-1e3f, 1e3f, 1)};
    EXPECT_NEAR(polygonIrradiance(corners, Vec3(0.0f), Vec3(0, 0, 1), 1.0), kPi, 1e-2);
}

}  // namespace
}  // namespace ears
