// Scene::mediaBounds(), the box the statistics cache's medium octree covers: the union of
// the regions the media fill, so that a small cloud in a large scene gets cells of its own;
// the whole scene (with the camera) for a medium with no boundary; a grid medium's own
// bounds where they are tighter than its boundary shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/log.h"
#include "fog_scene.h"

#include "scene/loader.h"
#include "scene/scene.h"

namespace ears {
namespace {

std::unique_ptr<Scene> load(const std::string& body, const std::string& sensorExtra = "") {
    const std::string xml = test::fogSceneXml(R"(
  <shape type="rectangle"><transform name="to_world"><scale value="20"/><translate z="-10"/></transform>
    <bsdf type="diffuse"/></shape>)" + body,
                                              sensorExtra);
    return loadSceneFromString(xml, ".", LoadOptions{}, "<test scene>");
}

void expectBox(const Bounds3& b, const Vec3& lo, const Vec3& hi) {
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(b.lo[a], lo[a], 1e-3f) << "axis " << a;
        EXPECT_NEAR(b.hi[a], hi[a], 1e-3f) << "axis " << a;
    }
}

const char* kFogSphere = R"(
  <shape type="sphere"><point name="center" x="%X" y="1" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="null"/><ref name="interior" id="%ID"/></shape>)";

std::string fogSphere(float x, const std::string& id = "fog") {
    std::string s = kFogSphere;
    s.replace(s.find("%X"), 2, std::to_string(x));
    s.replace(s.find("%ID"), 3, id);
    return s;
}

TEST(MediaBounds, AreTheUnionOfTheBoundedMedia) {
    // Two small spheres of fog, one of them in a second medium, in a 40 x 40 scene.
    auto scene = load(fogSphere(-3.0f) + R"(
  <medium type="homogeneous" id="smoke"><rgb name="sigma_t" value="2"/></medium>)" +
                      fogSphere(4.0f, "smoke"));
    expectBox(scene->mediaBounds(), Vec3(-3.5f, 0.5f, -0.5f), Vec3(4.5f, 1.5f, 0.5f));
    // The scene is much larger: the medium root does not follow it.
    EXPECT_GT(scene->bounds().extent().x, 30.0f);
}

TEST(MediaBounds, AMediumWithoutABoundaryCoversTheSceneAndTheCamera) {
    // The camera sits in the fog: it fills everything, so the whole scene and the camera.
    auto scene = load("", R"(
    <ref name="medium" id="fog"/>)");
    Bounds3 expected = scene->bounds();
    expected.expand(Vec3(0, 0, 30));
    expectBox(scene->mediaBounds(), expected.lo, expected.hi);
    // A shape whose outside is the fog: the same.
    auto outside = load(R"(
  <shape type="sphere"><float name="radius" value="0.5"/><bsdf type="diffuse"/>
    <ref name="exterior" id="fog"/></shape>)");
    expectBox(outside->mediaBounds(), expected.lo, expected.hi);
}

TEST(MediaBounds, AGridMediumIsClippedToItsGrid) {
    // A grid of 1 x 1 x 1 inside a boundary sphere of radius 2: density is zero outside
    // the grid, so the medium fills only the grid's box.
    auto scene = load(R"(
  <medium type="heterogeneous" id="cloud">
    <volume name="sigma_t" type="constvolume"><rgb name="value" value="1"/>
      <transform name="to_world"><translate x="0.5" y="-0.5" z="-0.5"/></transform></volume>
  </medium>
  <shape type="sphere"><float name="radius" value="2"/>
    <bsdf type="null"/><ref name="interior" id="cloud"/></shape>)");
    expectBox(scene->mediaBounds(), Vec3(0.5f, -0.5f, -0.5f), Vec3(1.5f, 0.5f, 0.5f));
}

TEST(MediaBounds, AreEmptyWhenNoMediumIsEntered) {
    // "fog" is declared by every scene here, but nothing has it inside or outside.
    auto scene = load("");
    EXPECT_TRUE(scene->hasMedia());
    EXPECT_FALSE(scene->mediaBounds().valid());
}

// A declared medium that neither the sensor nor any shape refers to has no effect: the load
// warns about it, naming its line; a medium that is used is not warned about.
TEST(MediaBounds, AMediumNothingEntersIsWarnedAbout) {
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    const auto warnedAbout = [&](const std::string& id) {
        return std::any_of(warnings.begin(), warnings.end(), [&](const auto& w) {
            return w.find("'" + id + "' is never entered") != std::string::npos;
        });
    };
    auto unused = load("");  // "fog", line 3 of every scene here
    EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const auto& w) {
        return w.find("<test scene>:3") != std::string::npos &&
               w.find("'fog' is never entered") != std::string::npos;
    }));
    warnings.clear();
    auto inside = load(fogSphere(0.0f));
    EXPECT_FALSE(warnedAbout("fog"));
    warnings.clear();
    auto camera = load("", R"(
    <ref name="medium" id="fog"/>)");
    EXPECT_FALSE(warnedAbout("fog"));
    setLogSink(nullptr);
}

// A medium so dense that the offset a ray takes past its boundary skips a noticeable
// optical depth (it would render darker than it is) is warned about at load; a thinner one
// is not.
TEST(MediaBounds, AMediumDenserThanTheBoundaryOffsetIsWarnedAbout) {
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    for (const char* sigma : {"1e6", "100"}) {
        warnings.clear();
        auto scene = load(R"(
  <medium type="homogeneous" id="thick"><rgb name="sigma_t" value=")" +
                          std::string(sigma) + R"("/></medium>)" + fogSphere(0.0f, "thick"));
        const bool warned = std::any_of(warnings.begin(), warnings.end(), [](const auto& w) {
            return w.find("optical depth") != std::string::npos;
        });
        EXPECT_EQ(warned, std::string(sigma) == "1e6") << sigma;
    }
    setLogSink(nullptr);
}

}  // namespace
}  // namespace ears
