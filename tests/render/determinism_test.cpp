// The image is a function of the seed only, not of the number of threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "render_test_util.h"

namespace ears {
namespace {

const char* kScene = R"(
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 1, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="30"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/><translate y="-1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
  </shape>
  <shape type="sphere"><float name="radius" value="0.8"/>
    <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="8"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
</scene>)";

Image renderWithThreads(int threads, uint64_t seed) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    auto scene = test::sceneFromXml(kScene);
    SessionOptions options;
    options.spp = 4;
    options.rrs = "classic";
    options.rrDepth = 2;
    options.seed = seed;
    return runRenderSession(*scene, options, nullptr).film->mean();
}

TEST(Determinism, SameSeedSameImageWhateverTheThreadCount) {
    const Image one = renderWithThreads(1, 42);
    const Image two = renderWithThreads(2, 42);
    const Image four = renderWithThreads(4, 42);
    ASSERT_EQ(one.pixels().size(), two.pixels().size());
    for (size_t i = 0; i < one.pixels().size(); ++i) {
        ASSERT_EQ(one.pixels()[i], two.pixels()[i]) << "pixel " << i;
        ASSERT_EQ(one.pixels()[i], four.pixels()[i]) << "pixel " << i;
        ASSERT_TRUE(one.pixels()[i].isFinite());
    }
}

TEST(Determinism, DifferentSeedsGiveDifferentImages) {
    const Image a = renderWithThreads(2, 1);
    const Image b = renderWithThreads(2, 2);
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) differing += !(a.pixels()[i] == b.pixels()[i]);
    EXPECT_GT(differing, a.pixels().size() / 2);
}

}  // namespace
}  // namespace ears
