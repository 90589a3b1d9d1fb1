// The learning methods' shadow-walk roulette relative to the pixel (render/volume_lighting.h,
// ShadowRoulette): the threshold it hands a walk, and that a light sample from a point in a
// grid medium keeps its mean under it (a z-test against the fixed threshold's estimate, per
// channel), while it traces fewer walks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "media/dense_grid.h"
#include "media/medium.h"
#include "media/vol_grid.h"
#include "render/volume_lighting.h"
#include "render_test_util.h"
#include "scene/scene.h"

namespace ears {
namespace {

TEST(ShadowWalkThreshold, FixedWithoutAnEdge) {
    const ShadowRoulette fixed;
    EXPECT_EQ(shadowWalkThreshold(fixed, 0.5f, 1.0f, 1.0f), kShadowRouletteThreshold);
    EXPECT_EQ(shadowWalkThreshold(fixed, 1e-6f, 0.1f, 0.5f), kShadowRouletteThreshold);
}

TEST(ShadowWalkThreshold, TheEdgeOverTheExpectedContributionInTheWalksUnits) {
    ShadowRoulette rule;
    rule.edge = 1.0f / 3.0f;
    // Unoccluded at half the pixel: the estimate must stay above 2/3 of its start.
    EXPECT_FLOAT_EQ(shadowWalkThreshold(rule, 0.5f, 1.0f, 1.0f), 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(shadowWalkThreshold(rule, 0.5f, 1.0f, 0.5f), 1.0f / 3.0f);
    // Walks before it kept half the contribution: twice the threshold.
    EXPECT_FLOAT_EQ(shadowWalkThreshold(rule, 0.5f, 0.5f, 1.0f), 4.0f / 3.0f);
    // A bright light sample: far below the fixed threshold.
    EXPECT_FLOAT_EQ(shadowWalkThreshold(rule, 100.0f, 1.0f, 1.0f), 1.0f / 300.0f);
    // Nothing to be relative to: the fixed threshold.
    EXPECT_EQ(shadowWalkThreshold(rule, 0.0f, 1.0f, 1.0f), kShadowRouletteThreshold);
    EXPECT_EQ(shadowWalkThreshold(rule, std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f),
              kShadowRouletteThreshold);
    EXPECT_EQ(shadowWalkThreshold(rule, std::numeric_limits<float>::infinity(), 1.0f, 1.0f),
              kShadowRouletteThreshold);
    // A vanishing one: a finite threshold (the survival probability rounds to 0).
    EXPECT_TRUE(std::isfinite(shadowWalkThreshold(rule, 1e-30f, 1e-30f, 1.0f)));
}

// A chromatic density ramp in a null-bounded cube, lit by an area light above (spectral-MIS
// walks) and a directional light (residual ratio tracking); the vertex is the cube's centre.
std::unique_ptr<Scene> rampScene() {
    const std::string path = ::testing::TempDir() + "/shadow_roulette_ramp.vol";
    const int n = 8;
    std::vector<float> density;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                for (int c = 0; c < 3; ++c)
                    density.push_back(0.5f + 4.0f * float(x + y + c) / float(2 * n));
    writeVolFile(path, DenseGrid(n, n, n, 3, density),
                 Bounds3{Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.5f, 0.5f)});
    return test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <medium type="heterogeneous" id="ramp">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value=")" +
                              path + R"("/><boolean name="use_grid_bbox" value="true"/></volume>
    <rgb name="albedo" value="0.8"/>
    <phase type="hg"><float name="g" value="0.4"/></phase>
  </medium>
  <shape type="cube"><transform name="to_world"><scale value="0.5"/></transform>
    <bsdf type="null"/><ref name="interior" id="ramp"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="4"/></emitter>
  </shape>
  <emitter type="directional">
    <vector name="direction" x="-0.5" y="-0.7" z="-0.3"/>
    <rgb name="irradiance" value="3"/>
  </emitter>
</scene>)");
}

test::LightSampleMean sampleLight(const Scene& scene, const ShadowRoulette& rule, int samples,
                                  uint64_t seed) {
    const VolumeLighting lighting(scene, false, LightSampling::Mis);
    const Medium* medium = scene.media.front().get();
    LightingVertex v;
    v.p = Vec3(0.05f, -0.1f, 0.02f);
    v.wo = Vec3(0.0f, 0.0f, 1.0f);
    v.phase = &medium->phase();
    v.medium = medium;
    test::LightSampleMean out;
    Pcg32 rng(seed, 7);
    for (int i = 0; i < samples; ++i) {
        TrackingWork work;
        double rays = 0;
        const int hero = std::min(2, int(rng.nextFloat() * 3.0f));
        const Rgb L = lighting.nextEvent(v, SpectralMisPath{},
                                         TrackingScope{rng, work, hero, rays, out.counters}, rule);
        out.stats.add(L);
    }
    return out;
}

TEST(ShadowRoulette, APixelRelativeRouletteKeepsTheLightSampleMeanAndTracesLess) {
    auto scene = rampScene();
    ASSERT_TRUE(scene->hasMedia());
    const int samples = 200000;
    const test::LightSampleMean fixed = sampleLight(*scene, ShadowRoulette{}, samples, 1);
    EXPECT_EQ(fixed.counters.kinds[1].lightSamplesRouletted, 0u);
    // Dim: most samples, unoccluded, are worth less than the edge and are rouletted before
    // they are traced. Bright: the walks roulette later than under the fixed threshold.
    test::expectPixelRelativeRouletteKeepsTheMean(
        fixed,
        [&](const ShadowRoulette& rule, uint64_t seed) {
            return sampleLight(*scene, rule, samples, seed);
        },
        [&](bool dim, const test::LightSampleMean& relative) {
            if (dim) {
                EXPECT_GT(relative.counters.kinds[1].lightSamplesRouletted, uint64_t(samples / 4));
                EXPECT_LT(relative.counters.shadowLookups, fixed.counters.shadowLookups);
            } else {
                EXPECT_GT(relative.counters.shadowLookups, fixed.counters.shadowLookups);
            }
        });
}

}  // namespace
}  // namespace ears
