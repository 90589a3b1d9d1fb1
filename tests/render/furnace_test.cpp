// Renders with analytic answers, checked per pixel by a z-test.
#include <gtest/gtest.h>

#include "render_test_util.h"

namespace ears {
namespace {

// The camera at the centre of a closed sphere whose inside is diffuse with albedo a and
// emits Le: every bounce sees the same radiance, so L = Le * sum_{k < depth} a^k, which is
// Le / (1 - a) without a depth limit.
const char* kEmissiveSphere = R"(
<scene version="3.0.0">
  <default name="max_depth" value="-1"/>
  <integrator type="path"><integer name="max_depth" value="$max_depth"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="70"/>
    <transform name="to_world"><lookat origin="0.1, 0.2, 0" target="0.3, 0.2, 1" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
    <film type="hdrfilm"><integer name="width" value="6"/><integer name="height" value="5"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="2"/>
    <boolean name="flip_normals" value="true"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.25, 0.8"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="1, 2, 0.5"/></emitter>
  </shape>
</scene>)";

Rgb emissiveSphereRadiance(int maxDepth) {
    const Rgb a(0.5f, 0.25f, 0.8f), Le(1, 2, 0.5f);
    Rgb sum, term(1.0f);
    for (int k = 0; k < maxDepth; ++k) {
        sum += term;
        term *= a;
    }
    return Le * sum;
}

TEST(Furnace, EmissiveDiffuseSphereWithClassicRoulette) {
    auto scene = test::sceneFromXml(kEmissiveSphere);
    SessionOptions options;
    options.spp = 2048;
    options.rrs = "classic";
    options.rrDepth = 1;
    options.seed = 3;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const Rgb a(0.5f, 0.25f, 0.8f), Le(1, 2, 0.5f);
    test::expectPixelsMatch(*r.film, Rgb(Le.r / (1 - a.r), Le.g / (1 - a.g), Le.b / (1 - a.b)));
}

TEST(Furnace, EmissiveDiffuseSphereWithoutRoulette) {
    auto scene = test::sceneFromXml(kEmissiveSphere, {{"max_depth", "60"}});
    const SessionResult r = test::renderScene(*scene, 512, "none", 4);
    test::expectPixelsMatch(*r.film, emissiveSphereRadiance(60));
}

TEST(Furnace, MaxDepthFollowsMitsubaSemantics) {
    for (int depth : {1, 2, 3}) {
        auto scene = test::sceneFromXml(kEmissiveSphere, {{"max_depth", std::to_string(depth)}});
        const SessionResult r = test::renderScene(*scene, 256, "none", 5 + uint64_t(depth));
        SCOPED_TRACE("max_depth " + std::to_string(depth));
        test::expectPixelsMatch(*r.film, emissiveSphereRadiance(depth));
    }
}

TEST(Furnace, WrongExpectationIsDetected) {
    // The z-test must be able to fail: compare against a value off by 2 %.
    auto scene = test::sceneFromXml(kEmissiveSphere, {{"max_depth", "2"}});
    const SessionResult r = test::renderScene(*scene, 4096, "none", 9);
    const Rgb truth = emissiveSphereRadiance(2);
    const Image mean = r.film->mean();
    const Image var = r.film->sampleVariance();
    int rejected = 0;
    for (int y = 0; y < r.film->height(); ++y)
        for (int x = 0; x < r.film->width(); ++x) {
            const double se = std::sqrt(var.at(x, y).g / 4096.0);
            if (std::fabs(mean.at(x, y).g - truth.g * 1.02) / se > 4) ++rejected;
        }
    EXPECT_GT(rejected, r.film->width() * r.film->height() / 2);
}

// A point light at the centre of a closed diffuse sphere of radius R: the direct
// irradiance I / R^2 is uniform, so L = a I / (pi R^2) / (1 - a) everywhere on the wall.
TEST(Furnace, PointLightInsideDiffuseSphere) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="path"/>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 0, 0.5" target="0, 1, 0.5" up="0, 0, 1"/></transform>
    <film type="hdrfilm"><integer name="width" value="5"/><integer name="height" value="5"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="3"/>
    <boolean name="flip_normals" value="true"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
  </shape>
  <emitter type="point">
    <point name="position" x="0" y="0" z="0"/>
    <rgb name="intensity" value="10, 5, 2"/>
  </emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    SessionOptions options;
    options.spp = 1024;
    options.rrs = "classic";
    options.rrDepth = 2;
    options.seed = 11;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const float a = 0.6f, R = 3.0f;
    const float k = a / (kPi * R * R) / (1 - a);
    test::expectPixelsMatch(*r.film, Rgb(10 * k, 5 * k, 2 * k));
}

// A convex diffuse object under a uniform environment L reflects a * L (no occlusion).
TEST(Furnace, DiffuseSphereUnderConstantEnvironment) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="path"/>
  <sensor type="perspective">
    <float name="fov" value="4"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="6"/><integer name="height" value="6"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="1"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.4, 0.2"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="2"/></emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    const SessionResult r = test::renderScene(*scene, 1024, "none", 12);
    test::expectPixelsMatch(*r.film, Rgb(1.4f, 0.8f, 0.4f));
}

// The back of a two-sided plane whose front is black and back white (0.8), under a sky of
// radiance 1: every pixel sees 0.8. Classic RR from the first vertex survives on
// throughput x albedo, and with the front's albedo alone it killed every path there.
TEST(Furnace, TheWhiteBackOfABlackFrontedTwoSidedPlaneWithClassicRoulette) {
    auto scene = test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, -4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/></transform>
    <bsdf type="twosided">
      <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
    </bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)");
    SessionOptions options;
    options.spp = 256;
    options.rrs = "classic";
    options.rrDepth = 1;
    options.seed = 11;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    test::expectPixelsMatch(*r.film, Rgb(0.8f));
}

}  // namespace
}  // namespace ears
