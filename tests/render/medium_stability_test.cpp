// Numerical stability of volumetric EARS where it is most at risk (issue 9): a dense,
// nearly white medium (albedo 0.999) with unlimited depth and splitting up to 20x, where
// learned factors above 1 at every vertex could grow a camera sample's tree without end.
// The splitting budget, the depth cap and the tracking work bound must keep every camera
// sample's work finite and reported, and nothing may turn into NaN or infinity.
#include <gtest/gtest.h>

#include <cmath>

#include "render_test_util.h"

namespace ears {
namespace {

const char* kDenseWhite = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="30"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="40"/><rgb name="albedo" value="0.999"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
  </medium>
  <shape type="sphere"><float name="radius" value="1"/><bsdf type="null"/><ref name="interior" id="m"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
</scene>)";

TEST(MediumStability, DenseWhiteMediumWithUnlimitedDepthAndSplittingStaysBounded) {
    auto scene = test::sceneFromXml(kDenseWhite);
    SessionOptions options;
    options.spp = 48;
    options.rrs = "ears-rrs";
    options.splittingMax = 20.0f;
    // Decide from every bin, however few its samples, so that the learned factors drive
    // the trees everywhere rather than the thin bins' classic RR.
    options.earsMinSamples = 0;
    options.seed = 5;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const nlohmann::json& s = r.stats;
    EXPECT_EQ(s["non_finite_samples"].get<uint64_t>(), 0u);
    for (const Rgb& p : r.images.color.pixels()) ASSERT_TRUE(p.isFinite());
    // Deep, wide trees happen (the medium is thick and white; without roulette paths run
    // into the depth cap of 1000) and the learned factors split at medium vertices.
    EXPECT_GT(s["media"]["real_scatter_events_per_sample"].get<double>(), 1.0);
    EXPECT_GT(s["rrs_by_kind"]["medium"]["split_vertices"].get<uint64_t>(), 0u);
    EXPECT_GT(s["max_cost_per_sample"].get<double>(), 100.0);
    // Every camera sample's work is finite and reported: the splitting budget (1e5 rays)
    // stops further splits, and each open branch then ends by roulette, the depth cap of
    // 1000 vertices or the work bound of 1e6 tentative collisions.
    const double maxCost = s["max_cost_per_sample"].get<double>();
    EXPECT_TRUE(std::isfinite(maxCost));
    EXPECT_GT(maxCost, 0.0);
    EXPECT_LT(maxCost, 2e6);
    EXPECT_TRUE(std::isfinite(s["mean_cost_per_sample"].get<double>()));
    for (const auto& it : s["iterations"]) {
        EXPECT_TRUE(std::isfinite(it["image_factor"].get<double>()));
        EXPECT_TRUE(std::isfinite(it["next_factor"].get<double>()));
        EXPECT_GT(it["next_factor"].get<double>(), 0.0);
    }
    const double medianFactor = s["rrs_by_kind"]["medium"]["mean_factor"].get<double>();
    EXPECT_TRUE(std::isfinite(medianFactor));
    EXPECT_LE(medianFactor, 20.0);
}

}  // namespace
}  // namespace ears
