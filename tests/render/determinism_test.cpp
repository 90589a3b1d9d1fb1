// The image is a function of the seed only, not of the number of threads, and every pass
// gives every pixel one sample however the threads share the tiles.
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
    <film type="hdrfilm"><integer name="width" value="$width"/><integer name="height" value="$height"/></film>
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

struct Rendered {
    Image mean;
    std::vector<uint64_t> counts;  // samples per pixel
};

Rendered renderWithThreads(int threads, uint64_t seed, int width = 40, int height = 30) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    std::string xml = kScene;
    xml.replace(xml.find("$width"), 6, std::to_string(width));
    xml.replace(xml.find("$height"), 7, std::to_string(height));
    auto scene = test::sceneFromXml(xml);
    SessionOptions options;
    options.spp = 4;
    options.rrs = "classic";
    options.rrDepth = 2;
    options.seed = seed;
    const SessionResult result = runRenderSession(*scene, options, nullptr);
    Rendered out{result.film->mean(), {}};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) out.counts.push_back(result.film->sampleCount(x, y));
    return out;
}

// The 40 x 30 image gets 16-pixel tiles on one thread and 8-pixel ones on two and four
// (tileEdgeFor), so the tile layout differs too.
TEST(Determinism, SameSeedSameImageWhateverTheThreadCount) {
    const Image one = renderWithThreads(1, 42).mean;
    const Image two = renderWithThreads(2, 42).mean;
    const Image four = renderWithThreads(4, 42).mean;
    ASSERT_EQ(one.pixels().size(), two.pixels().size());
    for (size_t i = 0; i < one.pixels().size(); ++i) {
        ASSERT_EQ(one.pixels()[i], two.pixels()[i]) << "pixel " << i;
        ASSERT_EQ(one.pixels()[i], four.pixels()[i]) << "pixel " << i;
        ASSERT_TRUE(one.pixels()[i].isFinite());
    }
}

// Many tiles of unequal cost (the sphere's tiles trace more than the floor's), partial tiles
// at the right and bottom edges, and more threads than cores: the threads take tiles from a
// queue sorted by the last pass's tile times, and still every pixel gets one sample per
// pass and the image does not depend on the thread count.
TEST(Determinism, EveryPixelGetsItsSamplesWhenThreadsShareManyTiles) {
    const int width = 150, height = 100;  // 5 x 4 tiles of 32 pixels, the last ones partial
    const Rendered one = renderWithThreads(1, 7, width, height);
    const Rendered three = renderWithThreads(3, 7, width, height);
    ASSERT_EQ(one.counts.size(), size_t(width * height));
    for (size_t i = 0; i < one.counts.size(); ++i) {
        ASSERT_EQ(one.counts[i], 4u) << "pixel " << i;
        ASSERT_EQ(three.counts[i], 4u) << "pixel " << i;
        ASSERT_EQ(one.mean.pixels()[i], three.mean.pixels()[i]) << "pixel " << i;
    }
}

TEST(Determinism, DifferentSeedsGiveDifferentImages) {
    const Image a = renderWithThreads(2, 1).mean;
    const Image b = renderWithThreads(2, 2).mean;
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) differing += !(a.pixels()[i] == b.pixels()[i]);
    EXPECT_GT(differing, a.pixels().size() / 2);
}

}  // namespace
}  // namespace ears
