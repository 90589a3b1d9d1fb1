// Outside check: Mitsuba 3's own render tests, compared per pixel with Mitsuba's
// reference mean and variance images exactly as Mitsuba's test suite does
// (../shared/scenes/README.md). Skips when the shared scenes are absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/image.h"
#include "render/render_session.h"
#include "render_test_util.h"
#include "scene/loader.h"
#include "support/statistics.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

const fs::path kMediaTests =
    fs::path(EARS_SHARED_DIR) / "scenes/mitsuba3/tests/scenes/participating_media";

struct ReferenceCase {
    const char* scene;       // file name in participating_media/
    const char* reference;   // <base> of refs/<base>_ref_rgb.exr
    const char* integrator;  // value for -D integrator=...
};

// Linear Rec. 709 RGB to CIE XYZ with the matrix of Mitsuba's Bitmap conversion.
Rgb linearRgbToXyz(const Rgb& c) {
    return {0.412453f * c.r + 0.357580f * c.g + 0.180423f * c.b,
            0.212671f * c.r + 0.715160f * c.g + 0.072169f * c.b,
            0.019334f * c.r + 0.119193f * c.g + 0.950227f * c.b};
}

Image toXyz(const Image& rgb) {
    Image xyz(rgb.width(), rgb.height());
    for (int y = 0; y < rgb.height(); ++y)
        for (int x = 0; x < rgb.width(); ++x) xyz.at(x, y) = linearRgbToXyz(rgb.at(x, y));
    return xyz;
}

// Mitsuba's criterion (src/render/tests/test_renders.py): spp = 2,000,000 / 2,304 at
// 48x48; per pixel-channel z = |mean - ref| sqrt(spp / max(var, 1e-4)),
// p = 2 (1 - Phi(z)); the scene passes when at least 99.75 % of pixel-channels have p
// above the Sidak level for alpha = 0.01. The channels are XYZ, not RGB: Mitsuba's moment
// integrator accumulates XYZ moments, the reference files hold their linear RGB images,
// and the test converts mean and variance back to XYZ before comparing. The stored RGB
// "variance" is therefore a linear mix of XYZ variances with negative coefficients
// (negative in hundreds of pixels of these scenes) and only means something in XYZ.
void runReferenceCase(const ReferenceCase& c) {
    const fs::path scenePath = kMediaTests / c.scene;
    if (!fs::exists(scenePath))
        GTEST_SKIP() << "shared Mitsuba 3 scenes not found at " << kMediaTests;
    const Image ref = toXyz(
        readImage((kMediaTests / "refs" / (std::string(c.reference) + "_ref_rgb.exr")).string()));
    const Image refVar = toXyz(readImage(
        (kMediaTests / "refs" / (std::string(c.reference) + "_ref_rgb_var.exr")).string()));

    LoadOptions load;
    load.defines = {{"integrator", c.integrator}, {"res", "48"}};
    auto scene = loadScene(scenePath.string(), load);
    const int spp = 2000000 / 2304;
    SessionOptions options;
    options.spp = spp;
    options.seed = 1;
    // No roulette, as in Mitsuba here: its volpath rolls only once depth > rr_depth = 5,
    // which max_depth = 6 never reaches (its path rolls on the last segment only). The
    // z-test measures our error in units of Mitsuba's per-sample deviation, so an extra
    // roulette at vertex 5 (classic RR, rrDepth 5) would only add variance that Mitsuba's
    // estimator does not have. Any unbiased policy converges to the same image.
    options.rrs = "none";
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const Image mean = toXyz(r.film->mean());
    ASSERT_EQ(mean.width(), ref.width());
    ASSERT_EQ(mean.height(), ref.height());

    const double alpha = 0.01;
    const double level = test::sidakLevel(alpha, double(ref.width()) * ref.height());
    int passed = 0, total = 0;
    double worstZ = 0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x)
            for (int k = 0; k < 3; ++k) {
                const double z = std::fabs(double(mean.at(x, y)[k]) - ref.at(x, y)[k]) *
                                 std::sqrt(spp / std::max(double(refVar.at(x, y)[k]), 1e-4));
                const double p = 2.0 * (1.0 - 0.5 * std::erfc(-z / std::sqrt(2.0)));
                passed += p > level;
                ++total;
                worstZ = std::max(worstZ, z);
            }
    const double fraction = double(passed) / total;
    std::printf("%s: %.2f %% of pixel-channels pass (worst z %.1f)\n", c.scene, 100.0 * fraction,
                worstZ);
    EXPECT_GE(fraction, 0.9975) << c.scene << ": " << passed << " of " << total
                                << " pixel-channels pass (worst z " << worstZ << ")";
}

TEST(MitsubaReference, SurfaceAreaLight) {
    runReferenceCase({"test_surf_area_light_volpath.xml", "test_surf_area_light", "path"});
}

TEST(MitsubaReference, HomogeneousMediumAreaLight) {
    runReferenceCase({"test_homo_area_light_volpath.xml", "test_homo_area_light", "volpath"});
}

TEST(MitsubaReference, HomogeneousMediumBehindNullBoundaryEnvmap) {
    runReferenceCase({"test_homo_null_envmap_volpath.xml", "test_homo_null_envmap", "volpath"});
}

TEST(MitsubaReference, ObjectInsideHomogeneousMedium) {
    runReferenceCase(
        {"test_homo_obj_inside_medium_volpath.xml", "test_homo_obj_inside_medium", "volpath"});
}

TEST(MitsubaReference, ChromaticHomogeneousMediumSpectralMis) {
    runReferenceCase(
        {"test_homo_spectral_sigmat_volpathmis.xml", "test_homo_spectral_sigmat", "volpathmis"});
}

TEST(MitsubaReference, HeterogeneousGridMedium) {
    runReferenceCase({"test_hetero_sigmat_volpath.xml", "test_hetero_sigmat", "volpath"});
}

// Mitsuba 3 semantics that the scenes above rely on, checked analytically. In volpath a
// thindielectric transmission is a null (pass-through) event: it is no bounce for
// max_depth, and shadow rays cross it with weight 1 - R'. A slab of absorbing medium
// (transmittance a) between two thin-dielectric faces, seen head-on against a constant
// environment Le, returns Le (R' + T'^2 a sum_k (R' a)^k) where the k-th term needs k
// internal reflections, i.e. k + 1 bounces (the front reflection R' needs one).
double thinSlabRadiance(int maxDepth, double le, double slabReflectance, double a) {
    // Emission found after j bounces counts when j < max_depth (-1: unlimited).
    auto allowed = [&](int bounces) { return maxDepth < 0 || bounces < maxDepth; };
    const double r = slabReflectance, t = 1 - r;
    double sum = allowed(1) ? r : 0.0;
    double term = t * t * a;  // straight through both faces: no bounce at all
    for (int k = 0; k < 2000 && allowed(k); ++k) {
        sum += term;
        term *= r * a;
    }
    return le * sum;
}

TEST(MitsubaSemantics, ThinDielectricTransmissionIsNoBounce) {
    const char* xml = R"(
<scene version="3.0.0">
  <default name="depth" value="-1"/>
  <integrator type="volpath"><integer name="max_depth" value="$depth"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="1"/>
    <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="3"/><integer name="height" value="3"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_a" value="0.4"/>
    <rgb name="sigma_s" value="0"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="5" y="5" z="0.5"/></transform>
    <bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>
    <ref name="interior" id="m"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="2"/></emitter>
</scene>)";
    // Normal incidence: R = ((eta - 1) / (eta + 1))^2, R' = 2R / (1 + R); slab depth 1.
    const double R = 0.04, slab = 2 * R / (1 + R), a = std::exp(-0.4);
    for (int depth : {1, 2, 3, -1}) {
        auto scene = test::sceneFromXml(xml, {{"depth", std::to_string(depth)}});
        const SessionResult r = test::renderScene(*scene, 2048, "none", 31 + depth);
        SCOPED_TRACE("max_depth " + std::to_string(depth));
        test::expectPixelsMatch(*r.film, Rgb(float(thinSlabRadiance(depth, 2.0, slab, a))));
    }
}

// A non-absorbing medium inside a thin-dielectric sphere under a constant environment:
// every pixel sees the environment, which holds only if shadow rays from the medium pass
// the shell with weight 1 - R' and MIS pairs them with pass-through phase samples.
TEST(MitsubaSemantics, ShadowRaysCrossThinDielectricShells) {
    const char* xml = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="30"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="5"/><integer name="height" value="5"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="0.7, 1.5, 3"/>
    <rgb name="albedo" value="1"/>
    <phase type="isotropic"/>
  </medium>
  <shape type="sphere">
    <float name="radius" value="1"/>
    <bsdf type="thindielectric"><float name="int_ior" value="1.7"/></bsdf>
    <ref name="interior" id="m"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1, 0.5, 2"/></emitter>
</scene>)";
    auto scene = test::sceneFromXml(xml);
    const SessionResult r = test::renderScene(*scene, 1024, "classic", 41);
    EXPECT_GT(r.run.counters.shadowRays, 0u);
    test::expectPixelsMatch(*r.film, Rgb(1, 0.5f, 2));
}

}  // namespace
}  // namespace ears
