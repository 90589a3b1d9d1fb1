// --checkpoints: the image a render would output if stopped at each requested time.
#include <gtest/gtest.h>

#include <vector>

#include "render/image_metrics.h"
#include "render_test_util.h"

namespace ears {
namespace {

// A furnace: an albedo-1 medium under a uniform environment returns the environment, so
// every pixel's exact value is known and the error of any image is measurable.
const char* kFurnace = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="30"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <medium type="homogeneous" id="m">
    <rgb name="sigma_t" value="2"/><rgb name="albedo" value="1"/>
    <phase type="hg"><float name="g" value="0.4"/></phase>
  </medium>
  <shape type="sphere"><float name="radius" value="1.2"/><bsdf type="null"/><ref name="interior" id="m"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";

struct Taken {
    double target, seconds;
    int spp;
    Image image;
};

std::vector<Taken> render(const Scene& scene, const std::string& method, double seconds,
                          const std::vector<double>& times, SessionResult* out = nullptr) {
    std::vector<Taken> taken;
    SessionOptions options;
    options.seconds = seconds;
    options.rrs = method;
    options.seed = 3;
    options.checkpoints.seconds = times;
    options.checkpoints.callback = [&](const Checkpoint& c) {
        taken.push_back({c.target, c.seconds, c.spp, c.image});
    };
    SessionResult r = runRenderSession(scene, options, nullptr);
    if (out) *out = std::move(r);
    return taken;
}

TEST(Checkpoints, SppGrowsAndTheErrorFallsOverTime) {
    auto scene = test::sceneFromXml(kFurnace);
    Image exact(16, 16);
    for (Rgb& p : exact.pixels()) p = Rgb(1.0f);
    for (const char* method : {"classic", "ears-rrs"}) {
        SCOPED_TRACE(method);
        const std::vector<double> times = {0.15, 0.6, 2.4};
        const std::vector<Taken> taken = render(*scene, method, 3.0, times);
        ASSERT_EQ(taken.size(), times.size());
        for (size_t i = 0; i < taken.size(); ++i) {
            EXPECT_DOUBLE_EQ(taken[i].target, times[i]);
            EXPECT_GE(taken[i].seconds, times[i]);
            for (const Rgb& p : taken[i].image.pixels()) ASSERT_TRUE(p.isFinite());
            if (i > 0) {
                EXPECT_GE(taken[i].spp, taken[i - 1].spp);
            }
        }
        // The expected relMSE falls as 1 / spp; over 256 pixels the measured relMSE is close
        // to its expectation, so with at least twice the passes it must be lower. (Not a
        // timing assertion: how many passes the times hold is only read.)
        const double early = relativeMse(taken.front().image, exact, 0.0);
        const double late = relativeMse(taken.back().image, exact, 0.0);
        if (taken.back().spp >= 2 * std::max(taken.front().spp, 1)) {
            EXPECT_LT(late, early) << "relMSE " << early << " at " << taken.front().spp << " spp, "
                                   << late << " at " << taken.back().spp << " spp";
        }
    }
}

// For a method that does not learn, the checkpoint is exactly the image of a render of
// that many passes with the same seed: what a render stopped then would output.
TEST(Checkpoints, APlainCheckpointIsTheImageOfARenderOfThatManyPasses) {
    auto scene = test::sceneFromXml(kFurnace);
    const std::vector<Taken> taken = render(*scene, "classic", 0.5, {0.2});
    ASSERT_EQ(taken.size(), 1u);
    ASSERT_GT(taken[0].spp, 0);
    SessionOptions options;
    options.spp = taken[0].spp;
    options.rrs = "classic";
    options.seed = 3;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    ASSERT_EQ(r.images.color.pixels().size(), taken[0].image.pixels().size());
    for (size_t i = 0; i < r.images.color.pixels().size(); ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(r.images.color.pixels()[i][c], taken[0].image.pixels()[i][c]) << i;
}

}  // namespace
}  // namespace ears
