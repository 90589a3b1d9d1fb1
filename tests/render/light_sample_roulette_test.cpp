// The learning methods' roulette of a light sample before its shadow ray is traced
// (render/shadow_roulette.h, lightSampleSurvivalWeight): its survival probability and
// weight, and that a surface light sample keeps its mean under it (a z-test per channel
// against the unrouletted estimate) while fewer shadow rays are traced.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "render/shadow_roulette.h"
#include "render/surface_lighting.h"
#include "render_test_util.h"
#include "scene/scene.h"

namespace ears {
namespace {

TEST(LightSampleSurvival, OneWithoutAnEdgeOrAtTheEdgeAndNoRandomNumberDrawn) {
    ShadowRoulette rule;
    Pcg32 rng(3, 1), untouched(3, 1);
    EXPECT_EQ(lightSampleSurvivalWeight(rule, 1e-4f, rng), 1.0f);
    rule.edge = 1.0f / 3.0f;
    EXPECT_EQ(lightSampleSurvivalWeight(rule, 1.0f / 3.0f, rng), 1.0f);
    EXPECT_EQ(lightSampleSurvivalWeight(rule, 50.0f, rng), 1.0f);
    // Nothing to be relative to (no pixel estimate, or a black sample): no roulette.
    EXPECT_EQ(lightSampleSurvivalWeight(rule, 0.0f, rng), 1.0f);
    EXPECT_EQ(lightSampleSurvivalWeight(rule, std::nanf(""), rng), 1.0f);
    EXPECT_EQ(rng.nextUint(), untouched.nextUint());
}

TEST(LightSampleSurvival, BelowTheEdgeSurvivesWithItsRatioToTheEdgeWeightedByTheInverse) {
    ShadowRoulette rule;
    rule.edge = 1.0f / 3.0f;
    const float relative = 0.05f;  // q = 0.15
    const double q = double(relative) / rule.edge;
    Pcg32 rng(11, 2);
    const int n = 200000;
    int survivors = 0;
    for (int i = 0; i < n; ++i) {
        const float w = lightSampleSurvivalWeight(rule, relative, rng);
        if (w == 0) continue;
        ++survivors;
        EXPECT_FLOAT_EQ(w, float(1.0 / q));
    }
    // Binomial count against n q (normal approximation, n q (1 - q) = 25,500).
    const double z = (survivors - n * q) / std::sqrt(n * q * (1 - q));
    EXPECT_GT(test::twoSidedNormalP(z), 1e-3) << survivors << " survivors of " << n;
}

// A diffuse floor under an area light, half of whose light a sphere hides from the vertex.
std::unique_ptr<Scene> floorScene() {
    return test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="path"/>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 3, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.8"/></bsdf>
  </shape>
  <shape type="sphere"><point name="center" x="0.3" y="0.8" z="0"/><float name="radius" value="0.35"/>
    <bsdf type="diffuse"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="90"/><translate y="1.6"/></transform>
    <emitter type="area"><rgb name="radiance" value="5"/></emitter>
  </shape>
</scene>)");
}

test::LightSampleMean sampleLight(const Scene& scene, const ShadowRoulette& rule, int samples,
                                  uint64_t seed) {
    const SurfaceLighting lighting(scene, false, LightSampling::Mis);
    SurfaceInteraction si;
    const Ray down{Vec3(0.1f, 0.3f, 0.05f), Vec3(0.0f, -1.0f, 0.0f)};  // below the sphere
    EXPECT_TRUE(scene.intersect(down, si));
    const Bsdf& bsdf = *si.shape->bsdf;
    const BsdfQuery query{si.uv};
    const Vec3 woLocal = si.shading.toLocal(si.wo);
    test::LightSampleMean out;
    Pcg32 rng(seed, 9);
    for (int i = 0; i < samples; ++i) {
        double rays = 0;
        const Rgb L = lighting.nextEvent(si, bsdf, query, woLocal, rng, rays, out.counters, rule);
        out.stats.add(L);
    }
    return out;
}

TEST(LightSampleRoulette, ASurfaceLightSampleKeepsItsMeanAndTracesFewerShadowRays) {
    auto scene = floorScene();
    const int samples = 200000;
    const test::LightSampleMean plain = sampleLight(*scene, ShadowRoulette{}, samples, 1);
    EXPECT_EQ(plain.counters.kinds[0].lightSamplesRouletted, 0u);
    // Dim: most samples are rouletted before they are traced; bright: none are.
    test::expectPixelRelativeRouletteKeepsTheMean(
        plain,
        [&](const ShadowRoulette& rule, uint64_t seed) {
            return sampleLight(*scene, rule, samples, seed);
        },
        [&](bool dim, const test::LightSampleMean& rouletted) {
            if (dim)
                EXPECT_GT(rouletted.counters.kinds[0].lightSamplesRouletted, uint64_t(samples / 2));
            else
                EXPECT_EQ(rouletted.counters.kinds[0].lightSamplesRouletted, 0u);
        });
}

}  // namespace
}  // namespace ears
