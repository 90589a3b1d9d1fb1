// Every emitter must return either no sample or a finite one, whatever the reference
// point: on the light itself, at the origin of an infinite light's frame, or very far away.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/image.h"
#include "core/rng.h"
#include "core/transform.h"
#include "scene/emitters/area_emitter.h"
#include "scene/emitters/constant_emitter.h"
#include "scene/emitters/directional_emitter.h"
#include "scene/emitters/envmap_emitter.h"
#include "scene/emitters/point_emitter.h"
#include "scene/emitters/spot_emitter.h"
#include "scene/interaction.h"
#include "scene/shape.h"

namespace ears {
namespace {

// A unit disk-like patch at the origin (z = 0, facing +z) sampled uniformly by area,
// written like a careless shape: it reports infinite or NaN densities at grazing angles,
// which the emitter must filter.
class CarelessPatch final : public Shape {
public:
    unsigned addToEmbree(RTCDevice, RTCScene) const override { return 0; }
    void fillInteraction(const Ray&, float, unsigned, float, float,
                         SurfaceInteraction&) const override {}
    Bounds3 bounds() const override {
        Bounds3 b;
        b.expand(Vec3(-1, -1, 0));
        b.expand(Vec3(1, 1, 0));
        return b;
    }
    float surfaceArea() const override { return 4; }
    std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const override {
        ShapeSample s;
        s.p = Vec3(2 * u.x - 1, 2 * u.y - 1, 0);
        s.n = Vec3(0, 0, 1);
        s.uv = u;
        const Vec3 d = s.p - ref;
        s.pdf = lengthSquared(d) / (4 * std::fabs(d.z) / length(d));  // inf or NaN possible
        return s;
    }
    float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const override {
        const Vec3 d = hit.p - ref;
        return lengthSquared(d) / (4 * std::fabs(d.z) / length(d));
    }
};

void expectFiniteSample(const std::optional<EmitterSample>& s, bool infinite) {
    if (!s) return;
    EXPECT_TRUE(isFinite(s->wi));
    EXPECT_NEAR(length(s->wi), 1.0f, 1e-4f);
    EXPECT_TRUE(s->radiance.isFinite());
    EXPECT_TRUE(std::isfinite(s->pdf));
    EXPECT_GT(s->pdf, 0.0f);
    if (infinite) {
        EXPECT_TRUE(std::isinf(s->dist));
    } else {
        EXPECT_TRUE(std::isfinite(s->dist));
        EXPECT_GT(s->dist, 0.0f);
    }
    EXPECT_TRUE(isFinite(s->p));
}

std::vector<Vec3> awkwardReferencePoints() {
    return {Vec3(0.0f),
            Vec3(1, 2, 3),
            Vec3(0.5f, 0.5f, 0),
            Vec3(1e30f, 0, 0),
            Vec3(-1e30f, 1e30f, 1e30f),
            Vec3(3e38f, -3e38f, 3e38f),
            Vec3(1e-30f, 0, 0),
            Vec3(0, 0, 1e-38f)};
}

std::vector<Vec2> awkwardSamples() {
    std::vector<Vec2> u = {Vec2(0, 0), Vec2(kOneMinusEpsilon, kOneMinusEpsilon),
                           Vec2(0, kOneMinusEpsilon), Vec2(0.5f, 0.5f)};
    Pcg32 rng(8, 8);
    for (int i = 0; i < 64; ++i) u.push_back(rng.next2D());
    return u;
}

TEST(EmitterRobustness, SamplesAreFiniteEverywhere) {
    CarelessPatch patch;
    auto area = std::make_shared<AreaEmitter>(std::make_shared<ConstantTexture>(Rgb(1.0f)));
    area->setShape(&patch);

    Image map(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) map.at(x, y) = Rgb(float(x + 1), float(y + 1), 1);
    map.at(0, 0) = Rgb(1e30f);  // a very bright texel at the pole

    std::vector<EmitterRef> finite = {
        area, std::make_shared<PointEmitter>(Vec3(1, 2, 3), Rgb(1e3f)),
        std::make_shared<SpotEmitter>(Transform::translate(Vec3(1, 2, 3)), Rgb(1.0f), 90.0f,
                                      60.0f)};
    std::vector<EmitterRef> infinite = {
        std::make_shared<DirectionalEmitter>(Vec3(0, 0, -1), Rgb(1.0f)),
        std::make_shared<ConstantEmitter>(Rgb(1.0f)),
        std::make_shared<EnvMapEmitter>(map, 1.0f, Transform::rotate(Vec3(1, 1, 0), 30.0f))};
    for (const EmitterRef& e : infinite) e->preprocess(Vec3(0.0f), 10.0f);

    for (const Vec3& ref : awkwardReferencePoints())
        for (const Vec2& u : awkwardSamples()) {
            for (const EmitterRef& e : finite) expectFiniteSample(e->sample(ref, u), false);
            for (const EmitterRef& e : infinite) expectFiniteSample(e->sample(ref, u), true);
        }
    // The point and spot lights sampled from their own position give no sample at all.
    EXPECT_FALSE(finite[1]->sample(Vec3(1, 2, 3), Vec2(0.5f, 0.5f)));
    EXPECT_FALSE(finite[2]->sample(Vec3(1, 2, 3), Vec2(0.5f, 0.5f)));
    for (const EmitterRef& e : finite) EXPECT_TRUE(std::isfinite(e->power()));
    for (const EmitterRef& e : infinite) EXPECT_TRUE(std::isfinite(e->power()));
}

TEST(EmitterRobustness, EscapedQueriesAreFinite) {
    Image map(5, 3);
    for (Rgb& c : map.pixels()) c = Rgb(2.0f);
    const EnvMapEmitter env(map, 1.0f, Transform());
    const ConstantEmitter constant(Rgb(1.0f));
    const std::vector<Vec3> dirs = {Vec3(0, 1, 0), Vec3(0, -1, 0),        Vec3(0, 0, -1),
                                    Vec3(0, 0, 1), Vec3(-0.0f, 1, -0.0f), Vec3(1e-30f, 1, 0),
                                    Vec3(0.0f),    Vec3(1e30f, 1e30f, 0), Vec3(1e-40f, 0, 0)};
    for (const Vec3& d : dirs) {
        for (const Emitter* e :
             {static_cast<const Emitter*>(&env), static_cast<const Emitter*>(&constant)}) {
            EXPECT_TRUE(e->radianceEscaped(d).isFinite());
            const float pdf = e->pdfEscaped(Vec3(0.0f), d);
            EXPECT_TRUE(std::isfinite(pdf));
            EXPECT_GE(pdf, 0.0f);
        }
    }
    // A constant map's pdf is finite and positive even exactly at the poles.
    EXPECT_GT(env.pdfEscaped(Vec3(0.0f), Vec3(0, 1, 0)), 0.0f);
    EXPECT_GT(env.pdfEscaped(Vec3(0.0f), Vec3(0, -1, 0)), 0.0f);
}

TEST(EmitterRobustness, AreaLightPdfSurfaceFiltersBadShapeDensities) {
    CarelessPatch patch;
    AreaEmitter area(std::make_shared<ConstantTexture>(Rgb(1.0f)));
    area.setShape(&patch);
    SurfaceInteraction hit;
    hit.p = Vec3(0.5f, 0, 0);
    hit.ng = Vec3(0, 0, 1);
    // Reference in the plane of the light: the shape says infinity, the emitter says 0.
    EXPECT_EQ(area.pdfSurface(Vec3(-0.5f, 0, 0), hit), 0.0f);
    EXPECT_EQ(area.pdfSurface(hit.p, hit), 0.0f);  // the reference on the light (0/0)
}

}  // namespace
}  // namespace ears
