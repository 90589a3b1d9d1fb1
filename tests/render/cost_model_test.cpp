// The cost model of the RRS decisions (render/cost_model.h): rays alone, or rays plus the
// tracking work of media with weights measured at start-up.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/cost_calibration.h"
#include "render/cost_model.h"
#include "render_test_util.h"

namespace ears {
namespace {

TEST(CostModel, WorkAddsWeightedLookupsAndSegmentsToTheRays) {
    CostModel rays;
    TrackingWork work;
    work.collisions = 100;
    work.segments = 10;
    EXPECT_DOUBLE_EQ(rays.cost(7, work), 7);
    CostModel weighted{CostMode::Work, 0.25, 0.5};
    EXPECT_DOUBLE_EQ(weighted.cost(7, work), 7 + 25 + 5);
    EXPECT_EQ(parseCostMode("work"), CostMode::Work);
    EXPECT_EQ(parseCostMode("time"), CostMode::Time);
    EXPECT_STREQ(costModeName(CostMode::Time), "time");
    EXPECT_THROW(parseCostMode("seconds"), InputError);
}

const char* kFog = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <medium type="heterogeneous" id="m">
    <volume name="sigma_t" type="constvolume"><rgb name="value" value="2"/>
      <transform name="to_world"><scale x="2" y="2" z="2"/><translate x="-1" y="-1" z="-1"/></transform></volume>
    <rgb name="albedo" value="0.9"/>
  </medium>
  <shape type="sphere"><float name="radius" value="1"/><bsdf type="null"/><ref name="interior" id="m"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";

TEST(CostModel, CalibrationMeasuresPositiveWeightsOnlyWithMedia) {
    auto fog = test::sceneFromXml(kFog);
    const CostCalibration c = calibrateWorkCost(*fog);
    EXPECT_EQ(c.model.mode, CostMode::Work);
    EXPECT_GT(c.raySeconds, 0);
    EXPECT_GT(c.model.perLookup, 0);
    EXPECT_TRUE(std::isfinite(c.model.perLookup));
    EXPECT_GT(c.model.perSegment, 0);
    auto empty = test::sceneFromXml(R"(
<scene version="3.0.0">
  <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="2"/><integer name="height" value="2"/></film></sensor>
  <shape type="sphere"/>
</scene>)");
    const CostCalibration none = calibrateWorkCost(*empty);
    EXPECT_EQ(none.model.perLookup, 0);
    EXPECT_EQ(none.model.perSegment, 0);
}

// A learning render with the work model charges the tracking: its mean cost per camera
// sample exceeds the rays per camera sample, and the JSON names the model and weights.
TEST(CostModel, TheWorkModelReachesTheLearningStatistics) {
    auto scene = test::sceneFromXml(kFog);
    SessionOptions options;
    options.spp = 24;
    options.rrs = "ears-rrs";
    options.seed = 3;
    options.cost = "work";
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const double samples = double(r.run.counters.cameraSamples);
    const double raysPerSample = double(r.run.counters.totalRays()) / samples;
    EXPECT_GT(r.stats["mean_cost_per_sample"].get<double>(), raysPerSample * 1.01);
    EXPECT_EQ(r.stats["cost_model"]["mode"], "work");
    EXPECT_GT(r.stats["cost_model"]["per_lookup"].get<double>(), 0);
    options.cost = "rays";
    const SessionResult plain = runRenderSession(*scene, options, nullptr);
    EXPECT_NEAR(plain.stats["mean_cost_per_sample"].get<double>(),
                double(plain.run.counters.totalRays()) / double(plain.run.counters.cameraSamples),
                1e-9);
}

}  // namespace
}  // namespace ears
