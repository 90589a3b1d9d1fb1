// The render-level stability matrix (issue 12): the whole renderer, with its learning
// loop, on tiny images of a medium sphere over a diffuse floor under an area light, at the
// extremes of every medium and scene parameter: sigma_t 1e-6 .. 1e6, albedo 0 .. 1 - 1e-6,
// HG g -0.999 .. 0.999, scene scales 1e-3 .. 1e4 and radiance up to 1e8, one factor at a
// time around a moderate base plus three corners that combine extremes. Each case renders
// with classic RR and EARS-RRS, with volpath and volpathmis. Nothing may reach an output
// as NaN or infinity (image and statistics), every camera sample's work stays within the
// renderer's bounds, and the learning cache stays within its memory cap. (The camera's
// near and far clip distances scale with the scene: Mitsuba's defaults, 1e-2 and 1e4,
// would clip the whole scene at the extreme scales.)
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "render_test_util.h"

namespace ears {
namespace {

struct StabilityCase {
    std::string name;
    double sigmaT = 1, albedo = 0.5, g = 0, scale = 1, radiance = 10;
};

std::vector<StabilityCase> stabilityCases() {
    std::vector<StabilityCase> cases{{"base"}};
    for (const double s : {1e-6, 1e-2, 1e2, 1e6}) {
        StabilityCase c{"sigma_t=" + std::to_string(s)};
        c.sigmaT = s;
        cases.push_back(c);
    }
    for (const double a : {0.0, 1 - 1e-6}) {
        StabilityCase c{"albedo=" + std::to_string(a)};
        c.albedo = a;
        cases.push_back(c);
    }
    for (const double g : {-0.999, 0.999}) {
        StabilityCase c{"g=" + std::to_string(g)};
        c.g = g;
        cases.push_back(c);
    }
    for (const double k : {1e-3, 1e4}) {
        StabilityCase c{"scale=" + std::to_string(k)};
        c.scale = k;
        cases.push_back(c);
    }
    StabilityCase bright{"radiance=1e8"};
    bright.radiance = 1e8;
    cases.push_back(bright);
    // Corners: a thick, white, forward-scattering medium; the thickest white medium in
    // the largest scene; the thinnest medium in the smallest scene under the brightest
    // light.
    cases.push_back({"thick white forward", 1e2, 1 - 1e-6, 0.999, 1, 10});
    cases.push_back({"densest white largest", 1e6, 1 - 1e-6, 0, 1e4, 10});
    cases.push_back({"thinnest smallest brightest", 1e-6, 0.5, -0.999, 1e-3, 1e8});
    return cases;
}

std::string sceneXml(const StabilityCase& c, const std::string& integrator) {
    std::ostringstream x;
    x.precision(9);
    const double s = c.scale;
    x << R"(<scene version="3.0.0">
  <integrator type=")"
      << integrator << R"("><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <float name="near_clip" value=")"
      << 1e-2 * s << R"("/><float name="far_clip" value=")" << 1e4 * s << R"("/>
    <transform name="to_world"><lookat origin="0, )"
      << s << ", " << 4 * s << R"(" target="0, )" << -0.5 * s << R"(, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value=")"
      << c.sigmaT << R"("/><rgb name="albedo" value=")" << c.albedo << R"("/>
    <phase type="hg"><float name="g" value=")"
      << c.g << R"("/></phase>
  </medium>
  <shape type="sphere"><float name="radius" value=")"
      << s << R"("/><bsdf type="null"/><ref name="interior" id="m"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value=")"
      << 0.5 * s << R"("/><rotate x="1" angle="90"/><translate y=")" << 2 * s << R"("/></transform>
    <emitter type="area"><rgb name="radiance" value=")"
      << c.radiance << R"("/></emitter>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value=")"
      << 3 * s << R"("/><rotate x="1" angle="-90"/><translate y=")" << -1.5 * s
      << R"("/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
  </shape>
</scene>)";
    return x.str();
}

// Every number in the statistics is finite (a NaN or infinity would reach the JSON).
void expectFiniteNumbers(const nlohmann::json& j, const std::string& path,
                         const std::string& what) {
    if (j.is_number_float()) {
        EXPECT_TRUE(std::isfinite(j.get<double>())) << what << ": statistic " << path;
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            expectFiniteNumbers(it.value(), path + "." + it.key(), what);
    } else if (j.is_array()) {
        for (size_t i = 0; i < j.size(); ++i)
            expectFiniteNumbers(j[i], path + "[" + std::to_string(i) + "]", what);
    }
}

TEST(StabilityMatrix, ExtremeMediaAndScalesGiveFiniteOutputsAndBoundedWork) {
    for (const StabilityCase& c : stabilityCases())
        for (const std::string integrator : {"volpath", "volpathmis"})
            for (const std::string rrs : {"classic", "ears-rrs"}) {
                const std::string what = c.name + ", " + integrator + ", " + rrs;
                auto scene = test::sceneFromXml(sceneXml(c, integrator));
                SessionOptions options;
                options.spp = 32;
                options.rrs = rrs;
                options.seed = 3;
                const SessionResult r = runRenderSession(*scene, options, nullptr);
                for (const Rgb& p : r.images.color.pixels()) ASSERT_TRUE(p.isFinite()) << what;
                const nlohmann::json& s = r.stats;
                expectFiniteNumbers(s, "", what);
                EXPECT_EQ(s["non_finite_samples"].get<uint64_t>(), 0u) << what;
                // The finite pixels above are the renderer's, not the output guard's.
                EXPECT_EQ(s["non_finite_pixels_repaired"].get<uint64_t>(), 0u) << what;
                // The work bounds: the splitting budget (1e5 rays per camera sample) and
                // the tracking bound (1e6 tentative collisions per segment walk), with
                // the depth cap of 1000 vertices behind them.
                EXPECT_LT(s["max_cost_per_sample"].get<double>(), 2e6) << what;
                if (s.contains("cache")) {
                    EXPECT_LE(s["cache"]["memory_bytes"].get<double>(),
                              s["cache"]["memory_cap_bytes"].get<double>())
                        << what;
                }
                // Something was rendered: the lit floor is in view past the medium.
                double sum = 0;
                for (const Rgb& p : r.images.color.pixels()) sum += p.average();
                EXPECT_GT(sum, 0.0) << what;
            }
}

}  // namespace
}  // namespace ears
