// Walks before scene queries (Scene::surfaceFreeEnd): inside a grid medium's box that no
// surface enters, a segment's walk runs to the box's exit before the scene is queried, and
// a walk that ends in a collision there makes no query at all. The boxes must be found
// only where no surface can be met, and renders with them must agree with renders that
// query first.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "media/dense_grid.h"
#include "media/vol_grid.h"
#include "render_test_util.h"
#include "scene/scene.h"

namespace ears {
namespace {

// A 12^3 grid filling [-1, 1] x [0, 1] x [-1, 1] (x, y, z), densest in the middle.
std::string gridFile() {
    const int n = 12;
    std::vector<float> density;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const float cx = (float(x) - 5.5f) / 6, cy = (float(y) - 5.5f) / 6,
                            cz = (float(z) - 5.5f) / 6;
                density.push_back(std::max(0.0f, 1.0f - (cx * cx + cy * cy + cz * cz)) * 3.0f +
                                  0.2f * float((x * 3 + y * 5 + z) % 4));
            }
    const std::string path = ::testing::TempDir() + "/surface_free_box.vol";
    writeVolFile(path, DenseGrid(n, n, n, 1, density),
                 Bounds3{Vec3(-1.0f, 0.0f, -1.0f), Vec3(1.0f, 1.0f, 1.0f)});
    return path;
}

// The grid in a null cube of half-size (1, boundaryHalfY, 1) centred at y = 0.5, over a
// ground plane at y = -0.5, lit by a sun and a sky; `extra` adds shapes.
std::string cloudScene(float boundaryHalfY = 0.5f, const std::string& extra = "") {
    return R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="12"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0.4, 0.8, 3.2" target="0, 0.4, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="10"/><integer name="height" value="10"/>
      <rfilter type="box"/></film>
  </sensor>
  <medium type="heterogeneous" id="smoke">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value=")" +
           gridFile() + R"("/>
      <boolean name="use_grid_bbox" value="true"/></volume>
    <rgb name="albedo" value="0.95, 0.9, 0.8"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="1" y=")" +
           std::to_string(boundaryHalfY) + R"(" z="1"/><translate y="0.5"/></transform>
    <bsdf type="null"/><ref name="interior" id="smoke"/>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/><translate y="-0.5"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.4"/></bsdf>
  </shape>
  <emitter type="directional"><vector name="direction" x="-0.5" y="-0.8" z="-0.3"/>
    <rgb name="irradiance" value="3"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.3, 0.4, 0.6"/></emitter>)" +
           extra + "\n</scene>";
}

TEST(SurfaceFreeBox, FoundOnlyWhereNoSurfaceEntersTheMediumsBox) {
    // The boundary on the grid's faces, and one taller than the grid (the box is then the
    // grid's): both leave the grid's box free.
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.5f))->surfaceFreeMedia(), 1u);
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.8f))->surfaceFreeMedia(), 1u);
    // A boundary lower than the grid cuts it: the box is clipped to the boundary's bounds,
    // on whose faces the boundary lies.
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.3f))->surfaceFreeMedia(), 1u);
    // Any surface inside the box, or through it, takes the box away.
    const std::string sphere = R"(
  <shape type="sphere"><point name="center" x="0.5" y="0.5" z="0"/><float name="radius" value="0.1"/></shape>)";
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.5f, sphere))->surfaceFreeMedia(), 0u);
    const std::string slab = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="0.3"/><translate x="0.9" y="0.5"/></transform></shape>)";
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.5f, slab))->surfaceFreeMedia(), 0u);
    // A rectangle lying on the box's top face does not.
    const std::string lid = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="-90"/><translate y="1"/></transform></shape>)";
    EXPECT_EQ(test::sceneFromXml(cloudScene(0.5f, lid))->surfaceFreeMedia(), 1u);
}

TEST(SurfaceFreeBox, FreeDistanceIsTheBoxExitForRaysStartingInside) {
    const auto scene = test::sceneFromXml(cloudScene(0.3f));
    const Medium* smoke = scene->media.at(0).get();
    Ray ray;
    ray.o = Vec3(0.25f, 0.5f, 0.0f);
    ray.d = Vec3(1, 0, 0);
    EXPECT_NEAR(scene->surfaceFreeEnd(smoke, ray), 0.75f, 1e-5f);
    ray.d = Vec3(0, 1, 0);  // clipped to the boundary's top face at y = 0.8
    EXPECT_NEAR(scene->surfaceFreeEnd(smoke, ray), 0.3f, 1e-5f);
    ray.d = normalize(Vec3(1, 0, 1));
    EXPECT_NEAR(scene->surfaceFreeEnd(smoke, ray), 0.75f * std::sqrt(2.0f), 1e-5f);
    ray.tMax = 0.5f;
    EXPECT_EQ(scene->surfaceFreeEnd(smoke, ray), 0.5f);
    // Outside the box, or in another medium: query first.
    ray.tMax = kInfinity;
    ray.o = Vec3(0.25f, 0.9f, 0.0f);
    EXPECT_EQ(scene->surfaceFreeEnd(smoke, ray), ray.tMin);
    ray.o = Vec3(0.25f, 0.5f, 0.0f);
    EXPECT_EQ(scene->surfaceFreeEnd(nullptr, ray), ray.tMin);
}

// With and without the boxes the renders are two unbiased estimates of one image: camera
// and continuation walks, residual-ratio shadow walks toward the sun and spectral-MIS ones
// toward the sky all start inside the box. Three boundaries: on the grid's faces, cutting
// the grid, and taller than it (walks leaving the box's top then go on to the boundary the
// query finds farther away).
TEST(SurfaceFreeBox, RendersAgreeWithRendersThatQueryFirst) {
    for (const float halfY : {0.5f, 0.3f, 0.8f}) {
        const std::string what = "boundary half-height " + std::to_string(halfY);
        auto scene = test::sceneFromXml(cloudScene(halfY));
        ASSERT_EQ(scene->surfaceFreeMedia(), 1u);
        const SessionResult walkFirst = test::renderScene(*scene, 4096, "classic", 41);
        scene->useSurfaceFreeBoxes(false);
        ASSERT_EQ(scene->surfaceFreeMedia(), 0u);
        const SessionResult queryFirst = test::renderScene(*scene, 4096, "classic", 42);
        const RenderCounters& c = walkFirst.run.counters;
        // Most medium vertices and many shadow walks saved their query.
        EXPECT_GT(double(c.sceneQueriesSkipped), 0.5 * double(c.kinds[1].vertices)) << what;
        EXPECT_EQ(queryFirst.run.counters.sceneQueriesSkipped, 0u) << what;
        test::expectFilmsAgree(*walkFirst.film, *queryFirst.film, what);
        test::expectFilmsAgree(*walkFirst.film, *queryFirst.film, what + ", whole image", 10);
    }
}

}  // namespace
}  // namespace ears
