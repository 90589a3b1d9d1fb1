// The output never holds NaN or infinity (issue 12): an environment map with NaN and
// infinite texels put NaN pixels into the EXR while the statistics said nothing was wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/image.h"
#include "render_test_util.h"

namespace ears {
namespace {

TEST(NonFiniteOutput, AnEnvmapWithNanTexelsGivesAFiniteImage) {
    const std::filesystem::path dir = ::testing::TempDir();
    const std::string map = (dir / "nan_envmap.exr").string();
    Image texels(8, 4);
    for (Rgb& p : texels.pixels()) p = Rgb(1.0f);
    texels.at(3, 1) = Rgb(NAN, 1.0f, 1.0f);
    texels.at(5, 2) = Rgb(INFINITY);
    writeExr(map, texels);
    auto scene = test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="90"/>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <shape type="sphere"><point name="center" x="0" y="0" z="3"/><float name="radius" value="1"/></shape>
  <emitter type="envmap"><string name="filename" value=")" +
                                    map + R"("/></emitter>
</scene>)");
    for (const char* method : {"classic", "ears-rrs"}) {
        SCOPED_TRACE(method);
        SessionOptions options;
        options.spp = 32;
        options.rrs = method;
        const SessionResult r = runRenderSession(*scene, options, nullptr);
        for (const Rgb& p : r.images.color.pixels()) ASSERT_TRUE(p.isFinite());
        // The map's texels were repaired on loading, so nothing non-finite reached a
        // sample or a pixel (both are counted when they do).
        EXPECT_EQ(r.run.counters.nonFiniteSamples, 0u);
        ASSERT_TRUE(r.stats.contains("non_finite_pixels_repaired"));
        EXPECT_EQ(r.stats["non_finite_pixels_repaired"].get<uint64_t>(), 0u);
    }
}

}  // namespace
}  // namespace ears
