// Surfaces and lights just outside a null-bounded medium (issue 14): a room whose walls,
// ceiling and light lie a few millimetres outside the box that bounds its fog. Shadow rays
// from the walls cross the box twice and end at a light 5 mm above its top face, mostly at
// grazing angles; before the fix the origin offset at each crossing shifted the ray into
// the light's own plane and the light occluded itself (up to 40 % of the direct light
// lost). The checks below do not depend on any other renderer:
//  * a box of vacuum (or a bare null surface) must change nothing in the image;
//  * light sampling alone, BSDF/phase sampling alone and their MIS combination are three
//    unbiased estimators of the same image and must agree per pixel, in real fog.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "media/dense_grid.h"
#include "media/vol_grid.h"
#include "render/surface_lighting.h"
#include "render_test_util.h"
#include "scene/scene.h"
#include "scene/shadow_ray.h"

namespace ears {
namespace {

// z is up: floor z = 0, ceiling z = 2, walls at x = +-1 and y = 1, open front; a light of
// half-size `lightHalf` 5 mm under the ceiling, facing down.
std::string room(const std::string& extra, int size, float lightHalf = 0.25f) {
    const std::string h = std::to_string(lightHalf);
    return R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="$depth"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/><string name="fov_axis" value="x"/>
    <transform name="to_world"><lookat origin="0, -3.5, 1" target="0, 0, 1" up="0, 0, 1"/></transform>
    <film type="hdrfilm"><integer name="width" value=")" +
           std::to_string(size) + R"("/><integer name="height" value=")" + std::to_string(size) +
           R"("/><rfilter type="box"/></film>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.73"/></bsdf>
  <shape type="rectangle"><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="180"/><translate z="2"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="1" z="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" z="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" z="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value=")" +
           h + R"("/><rotate x="1" angle="180"/><translate z="1.995"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>)" +
           extra + "\n</scene>";
}

// The box 1 cm inside the walls, floor and ceiling.
const char* kInsetBox = R"(
  <shape type="cube">
    <transform name="to_world"><scale x="0.99" y="0.99" z="0.99"/><translate z="1"/></transform>
    <bsdf type="null"/>%MEDIUM%
  </shape>)";

std::string insetBox(const std::string& mediumRef) {
    std::string s = kInsetBox;
    s.replace(s.find("%MEDIUM%"), 8, mediumRef);
    return s;
}

SessionResult render(const std::string& xml, const std::string& depth, int spp, uint64_t seed,
                     bool forceVolumetric = false, const std::string& lightSampling = "mis") {
    auto scene = test::sceneFromXml(xml, {{"depth", depth}});
    SessionOptions options;
    options.spp = spp;
    options.rrs = "classic";
    options.seed = seed;
    options.forceVolumetricIntegrator = forceVolumetric;
    options.lightSampling = lightSampling;
    return runRenderSession(*scene, options, nullptr);
}

const char* kVacuum = R"(
  <medium type="homogeneous" id="vacuum">
    <rgb name="sigma_s" value="0"/><rgb name="sigma_a" value="0"/>
  </medium>)";

TEST(NullBoundary, AVacuumBoxAroundTheRoomChangesNothingInTheVolumetricIntegrator) {
    const std::string with =
        room(std::string(kVacuum) + insetBox(R"(<ref name="interior" id="vacuum"/>)"), 16);
    const std::string without = room("", 16);
    // Direct light only (max_depth 2) isolates the shadow rays; full depth adds the walls'
    // indirect light, whose paths leave and re-enter the box.
    for (const char* depth : {"2", "-1"}) {
        SCOPED_TRACE(std::string("max_depth ") + depth);
        const SessionResult a = render(with, depth, 512, 11);
        const SessionResult b = render(without, depth, 512, 12, /*forceVolumetric=*/true);
        ASSERT_EQ(a.stats["integrator"], "volpath");
        ASSERT_EQ(b.stats["integrator"], "volpath");
        test::expectFilmsAgree(*a.film, *b.film, std::string("vacuum box, depth ") + depth);
    }
}

TEST(NullBoundary, ABareNullBoxChangesNothingInTheSurfaceIntegrator) {
    const std::string with = room(insetBox(""), 16);
    const std::string without = room("", 16);
    for (const char* depth : {"2", "-1"}) {
        SCOPED_TRACE(std::string("max_depth ") + depth);
        const SessionResult a = render(with, depth, 512, 13);
        const SessionResult b = render(without, depth, 512, 14);
        ASSERT_EQ(a.stats["integrator"], "path");
        test::expectFilmsAgree(*a.film, *b.film, std::string("null box, depth ") + depth);
    }
}

// In real fog the strategies see different paths: light sampling from the walls and from
// fog points just below the light (grazing shadow rays through the top face), and phase /
// BSDF samples that leave the box and hit the light. Each alone is unbiased.
TEST(NullBoundary, LightSamplingAndPhaseSamplingAgreeInFogUnderALightOutsideIt) {
    const std::string fog = R"(
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_s" value="0.35"/><rgb name="sigma_a" value="0.03"/>
    <phase type="hg"><float name="g" value="0.4"/></phase>
  </medium>)";
    // A larger light than the other tests: phase sampling alone must find it often enough
    // for its pixel means to be near normal at this sample count.
    const std::string xml = room(fog + insetBox(R"(<ref name="interior" id="fog"/>)"), 12, 0.5f);
    // Fog points a few millimetres below the light see it at grazing angles, where phase
    // sampling hits it rarely: the top rows' BSDF-only pixels rest on a few bright hits, so
    // that comparison pools 4 x 4 pixel blocks (light sampling finds every light point and
    // is compared per pixel).
    for (const char* depth : {"2", "4"}) {
        SCOPED_TRACE(std::string("max_depth ") + depth);
        const SessionResult mis = render(xml, depth, 2048, 21, false, "mis");
        const SessionResult nee = render(xml, depth, 2048, 22, false, "nee");
        const SessionResult bsdf = render(xml, depth, 4096, 23, false, "bsdf");
        EXPECT_EQ(nee.stats["light_sampling"], "nee");
        EXPECT_GT(mis.run.counters.realScatterEvents, 0u);
        // Shadow rays through homogeneous fog take the closed form: no lookups at all.
        EXPECT_EQ(mis.run.counters.shadowLookups, 0u);
        EXPECT_EQ(nee.run.counters.shadowLookups, 0u);
        test::expectFilmsAgree(*nee.film, *mis.film, std::string("nee vs mis, depth ") + depth);
        test::expectFilmsAgree(*bsdf.film, *mis.film, std::string("bsdf vs mis, depth ") + depth,
                               4);
    }
}

// The same in a grid medium with a directional light beside the area light: light sampling
// alone tracks every shadow ray by residual ratio tracking (no MIS weight reads it), the MIS
// combination tracks those toward the area light by the spectral-MIS walk and those toward
// the sun by residual tracking, and phase sampling alone takes no shadow ray toward the
// area light. All three must agree.
TEST(NullBoundary, LightSamplingAndPhaseSamplingAgreeInAGridMedium) {
    const int n = 16;
    std::vector<float> density;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                density.push_back(0.6f + 0.1f * float(x) + 0.1f * float((y * 7 + z * 3) % 5));
    const std::string volPath = ::testing::TempDir() + "/null_boundary_smoke.vol";
    writeVolFile(volPath, DenseGrid(n, n, n, 1, density),
                 Bounds3{Vec3(-0.99f, -0.99f, 0.01f), Vec3(0.99f, 0.99f, 1.99f)});
    const std::string smoke = R"(
  <medium type="heterogeneous" id="smoke">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value=")" +
                              volPath + R"("/>
      <boolean name="use_grid_bbox" value="true"/></volume>
    <rgb name="albedo" value="0.9, 0.8, 0.7"/>
    <phase type="hg"><float name="g" value="0.4"/></phase>
  </medium>
  <emitter type="directional"><vector name="direction" x="0.3" y="0.5" z="-1"/>
    <rgb name="irradiance" value="1.5"/></emitter>)";
    const std::string xml =
        room(smoke + insetBox(R"(<ref name="interior" id="smoke"/>)"), 12, 0.5f);
    const SessionResult mis = render(xml, "2", 8192, 31, false, "mis");
    const SessionResult nee = render(xml, "2", 8192, 32, false, "nee");
    const SessionResult bsdf = render(xml, "2", 4096, 33, false, "bsdf");
    EXPECT_GT(mis.run.counters.realScatterEvents, 0u);
    EXPECT_GT(nee.run.counters.shadowLookups, 0u);
    test::expectFilmsAgree(*nee.film, *mis.film, "grid medium, nee vs mis");
    test::expectFilmsAgree(*bsdf.film, *mis.film, "grid medium, bsdf vs mis", 4);
    // And over the whole image, where a small bias of one estimator everywhere would show
    // (a control optical depth 10 % short, about 4 % more light, fails per pixel already).
    test::expectFilmsAgree(*nee.film, *mis.film, "grid medium, whole image, nee vs mis", 12);
    test::expectFilmsAgree(*bsdf.film, *mis.film, "grid medium, whole image, bsdf vs mis", 12);
}

// The ray-level cause: from points on the walls and in the box's top layer, every shadow
// ray to a light sample must reach the light through the null box (nothing else is in the
// way), including rays that cross the top face a fraction of a millimetre from the light.
TEST(NullBoundary, ShadowRaysReachALightJustAboveANullSurfaceAtGrazingAngles) {
    auto scene = test::sceneFromXml(room(insetBox(""), 4), {{"depth", "-1"}});
    SurfaceLighting lighting(*scene, false);
    Pcg32 rng(5, 1);
    RenderCounters counters;
    double rays = 0;
    int blocked = 0, tried = 0;
    for (int i = 0; i < 20000; ++i) {
        // A point on the back wall (y = 1), anywhere between the floor and the ceiling.
        SurfaceInteraction wall;
        wall.p = Vec3(2 * rng.nextFloat() - 1, 1.0f, 0.02f + 1.97f * rng.nextFloat());
        wall.ng = Vec3(0, -1, 0);
        wall.shading = Frame::fromNormal(wall.ng);
        float pmf = 0;
        const Emitter* light = scene->sampleEmitter(rng.nextFloat(), &pmf);
        ASSERT_NE(light, nullptr);
        const std::optional<EmitterSample> es = light->sample(wall.p, rng.next2D());
        if (!es) continue;
        ++tried;
        if (!lighting.visible(wall, ShadowTarget(*es), rays, counters)) ++blocked;
    }
    EXPECT_GT(tried, 10000);
    EXPECT_EQ(blocked, 0) << blocked << " of " << tried << " shadow rays were blocked";
}

}  // namespace
}  // namespace ears
