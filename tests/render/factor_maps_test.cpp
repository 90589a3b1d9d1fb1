// --rrs-maps: the mean RRS factor per pixel, with a map per depth for each kind of vertex.
// Classic RR from depth 1 gives every first vertex a factor known in advance (throughput 1
// times the albedo), a different one per kind, so that a map that mixed the kinds, or
// read the wrong depth, shows a value it cannot have.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/render_report.h"
#include "render_test_util.h"

namespace ears {
namespace {

// A grey diffuse wall (albedo 0.5) under a white sky; in front of its left half, a box of
// dense grey fog (albedo 0.8, optical depth 20 across) that every camera ray there
// scatters in before it reaches the wall.
const char* kHalfFoggedWall = R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="10"/><translate z="-1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
  </shape>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="20"/>
    <rgb name="albedo" value="0.8"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="1.5" y="4" z="0.5"/><translate x="-1.5"/></transform>
    <bsdf type="null"/>
    <ref name="interior" id="fog"/>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";

const FactorMap& mapOf(const std::vector<FactorMap>& maps, VertexKind kind, int depth) {
    for (const FactorMap& map : maps)
        if (map.kind == kind && map.depth == depth) return map;
    throw std::runtime_error("no map");
}

TEST(FactorMaps, EachKindHasItsOwnMapsPerDepth) {
    auto scene = test::sceneFromXml(kHalfFoggedWall);
    SessionOptions options;
    options.spp = 8;
    options.rrs = "classic";
    options.rrDepth = 1;
    options.factorMaps = true;
    options.seed = 5;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const std::vector<FactorMap>& maps = r.images.factorMaps;
    ASSERT_EQ(maps.size(), 6u);  // the scene has media: three depths of each kind
    EXPECT_EQ(mapOf(maps, VertexKind::Surface, 1).name(), "surface_d1");
    EXPECT_EQ(mapOf(maps, VertexKind::Medium, 3).layerName(), "rrs_factor_medium_depth3");

    const Image& surface = mapOf(maps, VertexKind::Surface, 1).image;
    const Image& medium = mapOf(maps, VertexKind::Medium, 1).image;
    int fogged = 0, bare = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            // Every first vertex of a kind has the same factor, so a pixel's mean is that
            // factor, or 1 where the pixel saw no such vertex.
            const float s = surface.at(x, y)[0], m = medium.at(x, y)[0];
            EXPECT_TRUE(s == 1.0f || std::fabs(s - 0.5f) < 1e-5f) << x << "," << y << ": " << s;
            EXPECT_TRUE(m == 1.0f || std::fabs(m - 0.8f) < 1e-5f) << x << "," << y << ": " << m;
            if (x < 5) {  // behind the fog: no camera ray reaches the wall
                EXPECT_EQ(s, 1.0f) << x << "," << y;
                EXPECT_NEAR(m, 0.8f, 1e-5f) << x << "," << y;
                ++fogged;
            } else if (x > 10) {  // the bare wall: no medium vertex at depth 1
                EXPECT_NEAR(s, 0.5f, 1e-5f) << x << "," << y;
                EXPECT_EQ(m, 1.0f) << x << "," << y;
                ++bare;
            }
        }
    EXPECT_GT(fogged, 0);
    EXPECT_GT(bare, 0);
    // Behind the fog the second vertex, too, is in the fog (its mean free path is 0.05).
    EXPECT_NE(mapOf(maps, VertexKind::Medium, 2).image.at(2, 8)[0], 1.0f);
}

TEST(FactorMaps, SurfaceOnlyScenesWriteSurfaceMaps) {
    auto scene = test::sceneFromXml(R"(
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="10"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)");
    SessionOptions options;
    options.spp = 2;
    options.rrs = "classic";
    options.rrDepth = 1;
    options.factorMaps = true;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    ASSERT_EQ(r.images.factorMaps.size(), 3u);
    for (const FactorMap& map : r.images.factorMaps) EXPECT_EQ(map.kind, VertexKind::Surface);
    EXPECT_NEAR(mapOf(r.images.factorMaps, VertexKind::Surface, 1).image.at(1, 1)[0], 0.5f, 1e-5f);

    // The files: one false-colour PNG per map, and a layer per map in the EXR.
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "ears_factor_maps_test";
    std::filesystem::remove_all(dir);
    const OutputPaths paths = outputPathsFor((dir / "out.exr").string());
    writeRenderOutputs(paths, r.images, r.stats);
    for (int d = 1; d <= 3; ++d)
        EXPECT_TRUE(
            std::filesystem::exists(dir / ("out_rrs_surface_d" + std::to_string(d) + ".png")));
    EXPECT_FALSE(std::filesystem::exists(dir / "out_rrs_medium_d1.png"));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ears
