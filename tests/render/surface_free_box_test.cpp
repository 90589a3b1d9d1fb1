// Walks before scene queries (Scene::surfaceFreeEnd): inside a grid medium's box that no
// surface enters, a segment's walk runs to the box's exit before the scene is queried, and
// a walk that ends in a collision there makes no query at all. The boxes must be found
// only where no surface can be met, and renders with them must agree with renders that
// query first.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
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

// A box-shaped boundary of half-size (1, halfY, 1) centred at y = 0.5 with BSDF `bsdf`;
// `more` adds to the shape (an exterior medium, flipped normals).
std::string boundaryCube(float halfY, const std::string& bsdf = "null",
                         const std::string& more = "") {
    return R"(
  <shape type="cube">
    <transform name="to_world"><scale x="1" y=")" +
           std::to_string(halfY) + R"(" z="1"/><translate y="0.5"/></transform>
    <bsdf type=")" +
           bsdf + R"("/><ref name="interior" id="smoke"/>)" + more + R"(
  </shape>)";
}

// The faces of the box [-1, 1] x [0, top] x [-1, 1] (the grid's for top = 1) as an OBJ mesh
// with outward winding; `skipFace` (0-5: -x, +x, -y, +y, -z, +z) leaves one face open.
std::string boxObj(int skipFace = -1, float top = 1.0f) {
    const std::string path = ::testing::TempDir() + "/surface_free_box_" +
                             std::to_string(skipFace + 1) + "_" + std::to_string(top) + ".obj";
    std::FILE* f = std::fopen(path.c_str(), "w");
    for (int i = 0; i < 8; ++i)
        std::fprintf(f, "v %d %g %d\n", (i & 1) ? 1 : -1, double((i >> 1) & 1) * top,
                     (i & 4) ? 1 : -1);
    // Vertex i has x from bit 0, y from bit 1, z from bit 2 (OBJ indices from 1).
    const int faces[6][4] = {{1, 5, 7, 3}, {2, 4, 8, 6}, {1, 2, 6, 5},
                             {3, 7, 8, 4}, {1, 3, 4, 2}, {5, 6, 8, 7}};
    for (int face = 0; face < 6; ++face) {
        if (face == skipFace) continue;
        const int* q = faces[face];
        std::fprintf(f, "f %d %d %d\nf %d %d %d\n", q[0], q[1], q[2], q[0], q[2], q[3]);
    }
    std::fclose(f);
    return path;
}

std::string boundaryObj(int skipFace = -1, const std::string& more = "", float top = 1.0f) {
    return R"(
  <shape type="obj"><string name="filename" value=")" +
           boxObj(skipFace, top) + R"("/>
    <bsdf type="null"/><ref name="interior" id="smoke"/>)" +
           more + R"(
  </shape>)";
}

// The grid in `boundary` over a ground plane at y = -0.5, lit by a sun and a sky; `extra`
// adds shapes. `cameraInFog` fills a cube of half-size 12 around it all with the thin fog
// "fog", the camera's medium.
std::string sceneWithBoundary(const std::string& boundary, const std::string& extra = "",
                              bool cameraInFog = false) {
    return R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="12"/></integrator>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="0.15, 0.1, 0.05"/><rgb name="albedo" value="0.8"/>
  </medium>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0.4, 0.8, 3.2" target="0, 0.4, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="10"/><integer name="height" value="10"/>
      <rfilter type="box"/></film>)" +
           std::string(cameraInFog ? R"(
    <ref name="medium" id="fog"/>)"
                                   : "") +
           R"(
  </sensor>)" +
           std::string(cameraInFog ? R"(
  <shape type="cube"><transform name="to_world"><scale value="12"/></transform>
    <bsdf type="null"/><ref name="interior" id="fog"/></shape>)"
                                   : "") +
           R"(
  <medium type="heterogeneous" id="smoke">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value=")" +
           gridFile() + R"("/>
      <boolean name="use_grid_bbox" value="true"/></volume>
    <rgb name="albedo" value="0.95, 0.9, 0.8"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
  </medium>)" +
           boundary + R"(
  <shape type="rectangle">
    <transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/><translate y="-0.5"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.4"/></bsdf>
  </shape>
  <emitter type="directional"><vector name="direction" x="-0.5" y="-0.8" z="-0.3"/>
    <rgb name="irradiance" value="3"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.3, 0.4, 0.6"/></emitter>)" +
           extra + "\n</scene>";
}

// The grid in a null cube of half-size (1, boundaryHalfY, 1) centred at y = 0.5.
std::string cloudScene(float boundaryHalfY = 0.5f, const std::string& extra = "") {
    return sceneWithBoundary(boundaryCube(boundaryHalfY), extra);
}

const Medium* smokeOf(const Scene& scene) {
    for (const auto& m : scene.media)
        if (m->kind() == MediumKind::Grid) return m.get();
    return nullptr;
}

const Medium* fogOf(const Scene& scene) {
    for (const auto& m : scene.media)
        if (m->kind() != MediumKind::Grid) return m.get();
    return nullptr;
}

// A sphere inside a boundary taller than the grid (half-height 0.8), above the grid.
const std::string kSphereAboveGrid = R"(
  <shape type="sphere"><point name="center" x="0.5" y="1.15" z="0"/><float name="radius" value="0.1"/></shape>)";

TEST(SurfaceFreeBox, FoundOnlyWhereNoSurfaceEntersTheMediumsBox) {
    // A box-shaped boundary on the grid's faces, lower than the grid (cutting it) or taller:
    // the box is the boundary's, on whose faces it lies.
    const auto upwardExit = [](const Scene& scene) {
        Ray ray;
        ray.o = Vec3(0.25f, 0.5f, 0.0f);
        ray.d = Vec3(0, 1, 0);
        return scene.surfaceFreeEnd(smokeOf(scene), ray);
    };
    for (const float halfY : {0.5f, 0.3f, 0.8f}) {
        const auto scene = test::sceneFromXml(cloudScene(halfY));
        EXPECT_EQ(scene->surfaceFreeMedia(), 1u);
        EXPECT_NEAR(upwardExit(*scene), halfY, 1e-5f) << halfY;
    }
    // A surface inside the taller boundary but outside the grid: the box is the grid's.
    const auto clipped = test::sceneFromXml(cloudScene(0.8f, kSphereAboveGrid));
    EXPECT_EQ(clipped->surfaceFreeMedia(), 1u);
    EXPECT_NEAR(upwardExit(*clipped), 0.5f, 1e-5f);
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
    const Medium* smoke = smokeOf(*scene);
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

// Where the box's faces are the medium's whole boundary, a walk that reaches the box's
// exit crosses into the exterior there without a query. That takes null surfaces without
// emitters covering every face, normals out, one exterior, and no other surface near.
TEST(SurfaceFreeBox, BoundaryBoxOnlyWhereTheBoxFacesAreTheWholeBoundary) {
    const auto boundaryBoxOf = [](const std::string& xml) {
        const auto scene = test::sceneFromXml(xml);
        EXPECT_EQ(scene->surfaceFreeMedia(), 1u);
        const SurfaceFreeBox* box = scene->boundaryBox(smokeOf(*scene));
        return box ? std::optional<const Medium*>(box->outside) : std::nullopt;
    };
    // The cube on the grid's faces, lower than the grid and taller (the box is the cube).
    for (const float halfY : {0.5f, 0.3f, 0.8f})
        EXPECT_EQ(boundaryBoxOf(cloudScene(halfY)), std::optional<const Medium*>(nullptr));
    // When the box is the grid's, the boundary lies beyond it.
    EXPECT_EQ(boundaryBoxOf(cloudScene(0.8f, kSphereAboveGrid)), std::nullopt);
    // A boundary that reflects or refracts, or one with inward normals.
    EXPECT_EQ(boundaryBoxOf(sceneWithBoundary(boundaryCube(0.5f, "dielectric"))), std::nullopt);
    EXPECT_EQ(boundaryBoxOf(sceneWithBoundary(
                  boundaryCube(0.5f, "null", R"(<boolean name="flip_normals" value="true"/>)"))),
              std::nullopt);
    // The same box as a mesh; with one face open the medium goes on past it.
    EXPECT_EQ(boundaryBoxOf(sceneWithBoundary(boundaryObj())),
              std::optional<const Medium*>(nullptr));
    for (int open = 0; open < 6; ++open)
        EXPECT_EQ(boundaryBoxOf(sceneWithBoundary(boundaryObj(open))), std::nullopt) << open;
    // A surface on a face (it would be met where the ray leaves), or just outside one.
    const std::string lid = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="-90"/><translate y="1"/></transform></shape>)";
    EXPECT_EQ(boundaryBoxOf(cloudScene(0.5f, lid)), std::nullopt);
    const std::string nearLid = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="-90"/><translate y="1.00001"/></transform></shape>)";
    EXPECT_EQ(boundaryBoxOf(cloudScene(0.5f, nearLid)), std::nullopt);
    // The exterior is what the crossing enters.
    const auto inFog = test::sceneFromXml(sceneWithBoundary(
        boundaryCube(0.5f, "null", R"(<ref name="exterior" id="fog"/>)"), "", true));
    const SurfaceFreeBox* box = inFog->boundaryBox(smokeOf(*inFog));
    ASSERT_NE(box, nullptr);
    EXPECT_NE(fogOf(*inFog), nullptr);
    EXPECT_EQ(box->outside, fogOf(*inFog));
    // The fog's own boundary lets shadow rays through too: past the crossing they still
    // need closest-hit queries. Without it the cube is the only such surface.
    EXPECT_FALSE(box->onlyPassThrough);
    const auto alone = test::sceneFromXml(cloudScene(0.5f));
    ASSERT_NE(alone->boundaryBox(smokeOf(*alone)), nullptr);
    EXPECT_TRUE(alone->boundaryBox(smokeOf(*alone))->onlyPassThrough);
}

TEST(SurfaceFreeBox, RaysGoOnFromJustPastTheFaceTheyLeaveThrough) {
    SurfaceFreeBox free;
    free.box = Bounds3{Vec3(-1.0f, 0.0f, -1.0f), Vec3(1.0f, 1.0f, 1.0f)};
    Ray ray;
    ray.o = Vec3(0.25f, 0.5f, 0.1f);
    for (const Vec3& d : {Vec3(1, 0, 0), normalize(Vec3(0.3f, -1, 0.2f)),
                          normalize(Vec3(-0.2f, 0.1f, -1)), normalize(Vec3(1, 1, 1))}) {
        ray.d = d;
        float t = kInfinity;
        int axis = 0;
        for (int a = 0; a < 3; ++a) {
            if (d[a] == 0) continue;
            const float ta = ((d[a] > 0 ? free.box.hi[a] : free.box.lo[a]) - ray.o[a]) / d[a];
            if (ta < t) t = ta, axis = a;
        }
        const Vec3 p = free.originPastExit(ray, t);
        const float face = d[axis] > 0 ? free.box.hi[axis] : free.box.lo[axis];
        // Off the face by the spawn offset there, on the far side; elsewhere where the ray
        // leaves.
        const float offset = rayOffsetScale(ray.at(t));
        EXPECT_NEAR(p[axis], face + (d[axis] > 0 ? 1 : -1) * offset, 0.02f * offset) << axis;
        EXPECT_FALSE(free.box.contains(p));
        for (int a = 0; a < 3; ++a) {
            if (a != axis) {
                EXPECT_NEAR(p[a], ray.at(t)[a], 1e-6f);
            }
        }
    }
}

// With and without the boxes the renders are two unbiased estimates of one image: camera
// and continuation walks, residual-ratio shadow walks toward the sun and spectral-MIS ones
// toward the sky all start inside the box. Boundaries: on the grid's faces, cutting the
// grid, and taller than it (all three crossed without a query where the walks leave the
// box); taller than the grid with a sphere above it (the box is the grid's: walks leaving
// its top go on to the boundary the query finds farther away); and on the grid's faces
// with fog outside, which the crossings enter; and a boundary lower than the grid with its
// top open, through which the medium and its grid go on past the box.
TEST(SurfaceFreeBox, RendersAgreeWithRendersThatQueryFirst) {
    struct Case {
        std::string what, xml;
        double skippedPerMediumVertex;  // at least (fog vertices make no skips)
    };
    const std::vector<Case> cases = {
        {"boundary half-height 0.5", cloudScene(0.5f), 0.5},
        {"boundary half-height 0.3", cloudScene(0.3f), 0.5},
        {"boundary half-height 0.8", cloudScene(0.8f), 0.5},
        {"sphere above the grid", cloudScene(0.8f, kSphereAboveGrid), 0.5},
        {"fog outside",
         sceneWithBoundary(boundaryCube(0.5f, "null", R"(<ref name="exterior" id="fog"/>)"), "",
                           true),
         0.2},
        {"open top", sceneWithBoundary(boundaryObj(3, "", 0.6f)), 0.5},
    };
    for (const auto& [what, xml, skippedPerMediumVertex] : cases) {
        auto scene = test::sceneFromXml(xml);
        ASSERT_EQ(scene->surfaceFreeMedia(), 1u);
        const SessionResult walkFirst = test::renderScene(*scene, 4096, "classic", 41);
        scene->useSurfaceFreeBoxes(false);
        ASSERT_EQ(scene->surfaceFreeMedia(), 0u);
        const SessionResult queryFirst = test::renderScene(*scene, 4096, "classic", 42);
        const RenderCounters& c = walkFirst.run.counters;
        // Most medium vertices and many shadow walks saved their query.
        EXPECT_GT(double(c.sceneQueriesSkipped),
                  skippedPerMediumVertex * double(c.kinds[1].vertices))
            << what;
        EXPECT_EQ(queryFirst.run.counters.sceneQueriesSkipped, 0u) << what;
        test::expectFilmsAgree(*walkFirst.film, *queryFirst.film, what);
        test::expectFilmsAgree(*walkFirst.film, *queryFirst.film, what + ", whole image", 10);
    }
}

}  // namespace
}  // namespace ears
