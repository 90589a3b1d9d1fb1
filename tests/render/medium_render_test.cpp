// Volumetric renders with analytic answers, checked per pixel by a z-test.
#include <gtest/gtest.h>

#include <cmath>

#include "core/log.h"
#include "render_test_util.h"

namespace ears {
namespace {

// A non-absorbing medium inside a null-bounded sphere, lit by a uniform environment:
// radiance stays uniform everywhere, so every pixel equals the environment whatever the
// path does in the medium. Chromatic sigma_t exercises the spectral MIS of all channels.
TEST(MediumFurnace, AlbedoOneMediumUnderConstantEnvironmentReturnsTheEnvironment) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="30"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="6"/><integer name="height" value="6"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="0.5, 2, 8"/>
    <rgb name="albedo" value="1"/>
    <phase type="hg"><float name="g" value="0.6"/></phase>
  </medium>
  <shape type="sphere">
    <float name="radius" value="1"/>
    <bsdf type="null"/>
    <ref name="interior" id="m"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1, 0.5, 2"/></emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    SessionOptions options;
    options.spp = 512;
    options.rrs = "classic";
    options.rrDepth = 3;
    options.seed = 21;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    EXPECT_GT(r.run.counters.realScatterEvents, 0u);
    test::expectPixelsMatch(*r.film, Rgb(1, 0.5f, 2));
}

// A purely absorbing slab of thickness d in front of a uniform environment, seen head-on
// through a narrow field of view: L = Le exp(-sigma_a d) per channel (Beer-Lambert). The
// narrow view keeps the slant path within 1e-4 of d.
TEST(MediumSlab, TransmittanceFollowsBeerLambert) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="1"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_a" value="0.2, 1, 3"/>
    <rgb name="sigma_s" value="0"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="5" y="5" z="0.5"/></transform>
    <bsdf type="null"/>
    <ref name="interior" id="m"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="2"/></emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    const SessionResult r = test::renderScene(*scene, 4096, "none", 22);
    test::expectPixelsMatch(*r.film,
                            Rgb(2 * std::exp(-0.2f), 2 * std::exp(-1.0f), 2 * std::exp(-3.0f)));
}

// An emitting, absorbing slab (no scattering) against a black background:
// L = Le (1 - exp(-sigma_a d)).
TEST(MediumSlab, EmissionOnlyMediumMatchesTheIntegral) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="1"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_a" value="0.5, 1, 2"/>
    <rgb name="sigma_s" value="0"/>
    <rgb name="radiance" value="3, 2, 1"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="5" y="5" z="0.5"/></transform>
    <bsdf type="null"/>
    <ref name="interior" id="m"/>
  </shape>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    const SessionResult r = test::renderScene(*scene, 4096, "none", 23);
    test::expectPixelsMatch(*r.film, Rgb(3 * (1 - std::exp(-0.5f)), 2 * (1 - std::exp(-1.0f)),
                                         1 * (1 - std::exp(-2.0f))));
}

// A camera inside an infinite, non-absorbing homogeneous medium with an emissive sphere
// around it: the medium only redirects light inside a closed emitter of radiance Le, so
// every pixel sees Le (an interior furnace with scattering and NEE through the medium).
TEST(MediumFurnace, CameraInsideScatteringMediumInsideEmitter) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="0.8, 0.3, 1.5"/>
    <rgb name="albedo" value="1"/>
    <phase type="hg"><float name="g" value="-0.4"/></phase>
  </medium>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0.2, 0, 0" target="1, 0.3, 1" up="0, 1, 0"/></transform>
    <ref name="medium" id="fog"/>
    <film type="hdrfilm"><integer name="width" value="5"/><integer name="height" value="5"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="3"/>
    <boolean name="flip_normals" value="true"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="1.5"/></emitter>
  </shape>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    ASSERT_NE(scene->cameraMedium, nullptr);
    const SessionResult r = test::renderScene(*scene, 1024, "classic", 24);
    EXPECT_GT(r.run.counters.realScatterEvents, 0u);
    test::expectPixelsMatch(*r.film, Rgb(1.5f));
}

// Numerical stress through the whole integrator: extreme densities, albedos, anisotropy and
// scene scales give finite images and bounded work.
TEST(MediumStress, ExtremeParametersGiveFiniteImagesAndBoundedWork) {
    const std::string base = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <float name="near_clip" value="$near"/>
    <float name="far_clip" value="$far"/>
    <transform name="to_world"><lookat origin="0, 0, $dist" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="$sigma"/>
    <rgb name="albedo" value="$albedo"/>
    <phase type="hg"><float name="g" value="$g"/></phase>
  </medium>
  <shape type="sphere">
    <float name="radius" value="$radius"/>
    <bsdf type="null"/>
    <ref name="interior" id="m"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";
    int cases = 0;
    for (const char* scale : {"1e-3", "1", "1e4"})
        for (const char* sigma : {"1e-6", "1", "1e6"})
            for (const char* albedo : {"0", "0.999999"})
                for (const char* g : {"-0.999", "0.999"}) {
                    const double s = std::stod(scale);
                    // sigma is given per world unit; scale it with the scene so optical
                    // thicknesses stay extreme but comparable.
                    const std::string sigmaWorld = std::to_string(std::stod(sigma) / s);
                    auto scene = test::sceneFromXml(base, {{"dist", std::to_string(4 * s)},
                                                           {"radius", std::to_string(s)},
                                                           {"near", std::to_string(1e-2 * s)},
                                                           {"far", std::to_string(1e3 * s)},
                                                           {"sigma", sigmaWorld},
                                                           {"albedo", albedo},
                                                           {"g", g}});
                    SCOPED_TRACE(std::string("scale ") + scale + " sigma " + sigma + " albedo " +
                                 albedo + " g " + g);
                    const SessionResult r = test::renderScene(*scene, 8, "classic", 25);
                    ASSERT_EQ(r.run.counters.cameraSamples, 16u * 8u);
                    // The camera sees the sphere: rays cross its boundary.
                    EXPECT_GT(r.run.counters.continuationRays, 0u);
                    ++cases;
                    for (const Rgb& p : r.images.color.pixels()) {
                        ASSERT_TRUE(p.isFinite());
                        ASSERT_GE(p.minValue(), 0.0f);
                    }
                    // Work is bounded per camera sample by the tracking work limit.
                    EXPECT_LE(
                        double(r.run.counters.nullCollisions + r.run.counters.realScatterEvents),
                        1e6 * double(r.run.counters.cameraSamples));
                    EXPECT_EQ(r.run.counters.nonFiniteSamples, 0u);
                }
    EXPECT_EQ(cases, 36);
}

}  // namespace
}  // namespace ears

namespace ears {
namespace {

// Partly overlapping interiors are resolved by the boundary crossed last; the loader says so.
TEST(MediumBinding, PartlyOverlappingMediaAreReported) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <medium type="homogeneous" id="a"><rgb name="sigma_t" value="1"/></medium>
  <medium type="homogeneous" id="b"><rgb name="sigma_t" value="2"/></medium>
  <shape type="sphere" id="left"><point name="center" x="-0.5" y="0" z="0"/><float name="radius" value="1"/>
    <bsdf type="null"/><ref name="interior" id="a"/></shape>
  <shape type="sphere" id="right"><point name="center" x="0.5" y="0" z="0"/><float name="radius" value="1"/>
    <bsdf type="null"/><ref name="interior" id="b"/></shape>
</scene>)";
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    auto scene = test::sceneFromXml(xml);
    setLogSink(nullptr);
    bool reported = false;
    for (const std::string& w : warnings) reported |= w.find("overlap") != std::string::npos;
    EXPECT_TRUE(reported);
}

// Nested media (the inner shape declares the outer medium as its exterior) are exact and
// not reported: an inner absorbing ball inside an outer one, seen head-on, transmits
// exp(-(sigma_out (2 R_out - 2 R_in) + sigma_in 2 R_in)).
TEST(MediumBinding, NestedMediaFollowBeerLambertThroughBoth) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="0.2"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="2"/><integer name="height" value="2"/></film>
  </sensor>
  <medium type="homogeneous" id="outer"><rgb name="sigma_a" value="0.3"/><rgb name="sigma_s" value="0"/></medium>
  <medium type="homogeneous" id="inner"><rgb name="sigma_a" value="1.2"/><rgb name="sigma_s" value="0"/></medium>
  <shape type="sphere"><float name="radius" value="2"/><bsdf type="null"/><ref name="interior" id="outer"/></shape>
  <shape type="sphere"><float name="radius" value="0.5"/><bsdf type="null"/>
    <ref name="interior" id="inner"/><ref name="exterior" id="outer"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    auto scene = test::sceneFromXml(xml);
    setLogSink(nullptr);
    for (const std::string& w : warnings) EXPECT_EQ(w.find("overlap"), std::string::npos) << w;
    const SessionResult r = test::renderScene(*scene, 8192, "none", 26);
    // The narrow view keeps chords within 1e-5 of the diameters.
    test::expectPixelsMatch(*r.film, Rgb(std::exp(-(0.3f * 3.0f + 1.2f * 1.0f))));
}

// The denoiser's feature layers of a camera path whose first real event is in a medium are
// the medium's: its single-scattering albedo and no normal. A slab of optical depth 1 (albedo
// 0.4) seen head-on in front of a diffuse wall (reflectance 0.8): a camera ray reaches the
// wall with probability p = e^-1, so the albedo layer's mean is 0.8 p + 0.4 (1 - p) and the
// normal layer's is p (0, 0, 1). Taking the first surface the path finds instead would give
// the wall's albedo to paths that scattered in the slab and then reached the wall.
TEST(MediumFeatures, FirstScatterInAMediumGivesTheMediumsAlbedoAndNoNormal) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="1"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="1"/>
    <rgb name="albedo" value="0.4"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="5" y="5" z="0.5"/></transform>
    <bsdf type="null"/>
    <ref name="interior" id="m"/>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="5" y="5"/><translate z="-2"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    SessionOptions options;
    options.spp = 2048;
    options.rrs = "classic";
    options.seed = 25;
    options.auxiliary = true;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    ASSERT_FALSE(r.images.albedo.empty());
    ASSERT_FALSE(r.images.normal.empty());
    const double p = std::exp(-1.0);
    // Each sample's albedo is 0.8 or 0.4 and its normal's z 1 or 0: Bernoulli(p) scaled.
    const double n = 2048;
    const double seAlbedo = 0.4 * std::sqrt(p * (1 - p) / n), seNormal = std::sqrt(p * (1 - p) / n);
    const double level = test::sidakLevel(1e-3, 2.0 * 16);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const Rgb a = r.images.albedo.at(x, y), nrm = r.images.normal.at(x, y);
            EXPECT_GT(test::twoSidedNormalP((a.g - (0.8 * p + 0.4 * (1 - p))) / seAlbedo), level)
                << "albedo " << a.g << " at " << x << "," << y;
            EXPECT_GT(test::twoSidedNormalP((nrm.b - p) / seNormal), level)
                << "normal z " << nrm.b << " at " << x << "," << y;
            EXPECT_EQ(a.r, a.g);
            EXPECT_NEAR(nrm.r, 0.0f, 1e-6f);
            EXPECT_NEAR(nrm.g, 0.0f, 1e-6f);
        }
}

}  // namespace
}  // namespace ears
