// The load's warning that a medium's interior is bounded by surfaces that do not close
// (Scene::build, scene/medium_closure.h): a box missing a face, a lone rectangle and a disk
// leak; a cube, a sphere and a box drawn as six separate rectangles do not, nor does a
// triangle soup whose corner copies differ by rounding; the objects inside a medium are
// part of its boundary; the camera's medium and unbounded media are not checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/log.h"
#include "core/rng.h"
#include "fog_scene.h"
#include "scene/loader.h"
#include "scene/medium_closure.h"
#include "scene/scene.h"

namespace ears {
namespace {

// Loads a scene whose body is `shapes` with a medium "fog", and returns the warnings that
// say a medium leaks.
std::vector<std::string> leakWarnings(const std::string& shapes,
                                      const std::string& sensorExtra = "") {
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning" && message.find("leaks") != std::string::npos)
            warnings.push_back(message);
    });
    const std::string xml = test::fogSceneXml(shapes, sensorExtra);
    (void)loadSceneFromString(xml, ".", LoadOptions{}, "<test scene>");
    setLogSink(nullptr);
    return warnings;
}

// One face of a box of half-size 1.3 around (0.1, 0.2, 0.3), as a separate rectangle.
std::string boxFace(const std::string& rotation) {
    return R"(
  <shape type="rectangle"><transform name="to_world"><translate z="1"/>)" +
           rotation +
           R"(<scale value="1.3"/><translate x="0.1" y="0.2" z="0.3"/></transform>
    <bsdf type="null"/><ref name="interior" id="fog"/></shape>)";
}

const std::vector<std::string> kFaceRotations = {
    "",
    R"(<rotate y="1" angle="180"/>)",
    R"(<rotate y="1" angle="90"/>)",
    R"(<rotate y="1" angle="-90"/>)",
    R"(<rotate x="1" angle="90"/>)",
    R"(<rotate x="1" angle="-90"/>)",
};

TEST(MediumClosure, ClosedBoundariesAreNotWarnedAbout) {
    EXPECT_TRUE(leakWarnings(R"(
  <shape type="cube"><bsdf type="null"/><ref name="interior" id="fog"/></shape>)")
                    .empty());
    EXPECT_TRUE(leakWarnings(R"(
  <shape type="sphere"><bsdf type="null"/><ref name="interior" id="fog"/></shape>)")
                    .empty());
    std::string sixFaces;
    for (const std::string& r : kFaceRotations) sixFaces += boxFace(r);
    EXPECT_TRUE(leakWarnings(sixFaces).empty());
}

TEST(MediumClosure, OpenBoundariesAreWarnedAbout) {
    std::string fiveFaces;
    for (size_t i = 0; i + 1 < kFaceRotations.size(); ++i) fiveFaces += boxFace(kFaceRotations[i]);
    const auto box = leakWarnings(fiveFaces);
    ASSERT_EQ(box.size(), 1u);
    EXPECT_NE(box[0].find("4 open edges"), std::string::npos) << box[0];  // the missing face's
    EXPECT_NE(box[0].find("and 4 more"), std::string::npos) << box[0];
    const auto rectangle = leakWarnings(boxFace(""));
    ASSERT_EQ(rectangle.size(), 1u);
    EXPECT_NE(rectangle[0].find("4 open edges"), std::string::npos) << rectangle[0];
    const auto disk = leakWarnings(R"(
  <shape type="disk" id="lid"><bsdf type="null"/><ref name="interior" id="fog"/></shape>)");
    ASSERT_EQ(disk.size(), 1u);
    EXPECT_NE(disk[0].find("'lid'"), std::string::npos) << disk[0];
    EXPECT_NE(disk[0].find("disk"), std::string::npos) << disk[0];
}

// The objects in a fog box give the fog as their exterior: they bound it too. Closed ones
// inside a closed box draw no warning; a box missing a face draws one though something is
// inside it; an open object in the fog (its back face has no fog) draws one.
TEST(MediumClosure, ObjectsInsideAMediumArePartOfItsBoundary) {
    std::string sixFaces, fiveFaces;
    for (size_t i = 0; i < kFaceRotations.size(); ++i) {
        sixFaces += boxFace(kFaceRotations[i]);
        if (i + 1 < kFaceRotations.size()) fiveFaces += boxFace(kFaceRotations[i]);
    }
    const std::string ballInside = R"(
  <shape type="sphere"><float name="radius" value="0.5"/><bsdf type="diffuse"/>
    <ref name="exterior" id="fog"/></shape>)";
    const std::string sheetInside = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/></transform>
    <bsdf type="diffuse"/><ref name="exterior" id="fog"/></shape>)";
    EXPECT_TRUE(leakWarnings(sixFaces + ballInside).empty());
    EXPECT_EQ(leakWarnings(fiveFaces + ballInside).size(), 1u);
    EXPECT_EQ(leakWarnings(sixFaces + sheetInside).size(), 1u);
}

// Media with no closed region to leak from are not checked: the camera's medium, a medium
// that no surface has inside it (outside every surface that names it), and surfaces with the
// medium on both sides, which are no boundary.
TEST(MediumClosure, MediaWithoutABoundedRegionAreNotChecked) {
    EXPECT_TRUE(leakWarnings(R"(
  <shape type="rectangle"><bsdf type="null"/><ref name="interior" id="fog"/>
    <ref name="exterior" id="fog"/></shape>)")
                    .empty());
    EXPECT_TRUE(leakWarnings(R"(
  <shape type="rectangle"><bsdf type="diffuse"/><ref name="exterior" id="fog"/></shape>)")
                    .empty());
    EXPECT_TRUE(leakWarnings(boxFace(""), R"(
    <ref name="medium" id="fog"/>)")
                    .empty());
}

// Triangles given one by one, each corner its own copy (as in a file without shared
// vertices). Test only: it lets findMediumClosure be checked on exact coordinates.
class TriangleSoup final : public Shape {
public:
    explicit TriangleSoup(const std::vector<std::array<Vec3, 3>>& triangles) {
        for (const auto& t : triangles)
            for (const Vec3& p : t) {
                mesh_.indices.push_back(uint32_t(mesh_.positions.size()));
                mesh_.positions.push_back(p);
            }
    }
    unsigned addToEmbree(RTCDevice, RTCScene) const override { return 0; }
    void fillInteraction(const Ray&, float, unsigned, float, float,
                         SurfaceInteraction&) const override {}
    Bounds3 bounds() const override {
        Bounds3 b;
        for (const Vec3& p : mesh_.positions) b.expand(p);
        return b;
    }
    float surfaceArea() const override { return 1; }
    std::optional<ShapeSample> sampleFrom(const Vec3&, Vec2) const override { return {}; }
    float pdfFrom(const Vec3&, const SurfaceInteraction&) const override { return 0; }
    Closure closure() const override { return Closure::Triangles; }
    const MeshData* worldMesh() const override { return &mesh_; }

private:
    MeshData mesh_;
};

// A closed tetrahedron spanning the unit cube (diagonal 1.73, so a weld tolerance of
// 1.73e-6) whose every corner copy is moved by up to 3e-7 on each axis: the welded surface
// closes. Every corner has a coordinate 0 on at least two axes, a face of the weld's hash
// cells whatever their size, so copies fall on both sides of cell faces. Moved by 1e-4
// instead, no copy welds and all 12 edge copies are open.
TEST(MediumClosure, CornerCopiesWeldAcrossCellFaces) {
    const float tolerance = std::sqrt(3.0f) * 1e-6f;
    const Vec3 corners[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const float jitter : {3e-7f, 1e-4f}) {
        Pcg32 rng(11, 1);
        std::vector<std::array<Vec3, 3>> triangles;
        for (const auto& f : faces) {
            std::array<Vec3, 3> t;
            for (int k = 0; k < 3; ++k) {
                const Vec3 moved(rng.nextFloat() * 2 - 1, rng.nextFloat() * 2 - 1,
                                 rng.nextFloat() * 2 - 1);
                t[k] = corners[f[k]] + moved * jitter;
            }
            triangles.push_back(t);
        }
        const TriangleSoup soup(triangles);
        const MediumClosure closure = findMediumClosure({&soup});
        EXPECT_TRUE(closure.checked);
        EXPECT_EQ(closure.openEdges, jitter < tolerance ? 0u : 12u) << "jitter " << jitter;
    }
}

}  // namespace
}  // namespace ears
