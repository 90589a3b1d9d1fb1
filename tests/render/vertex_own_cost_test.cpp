// Each vertex kind's own cost (VertexKindCounters::ownCostSum, the JSON's
// rrs_by_kind.<kind>.cost_share): a vertex's subtree cost less that of the deciding vertices
// in it, so that over both kinds the own costs add up to all of a camera sample's cost after
// the path's first deciding vertex, each ray counted once.
#include <gtest/gtest.h>

#include <functional>

#include "render/rrs_vertex.h"
#include "render_test_util.h"

namespace ears {
namespace {

// Splits surface vertices in two and continues medium vertices once.
struct FixedFactors {
    float factor(const VertexContext& ctx) const {
        return ctx.kind == VertexKind::Surface ? 2.0f : 1.0f;
    }
    void record(const VertexContext&, const Rgb&, const Rgb&, double, int) {}
};

// A hand-built splitting tree: vertex(ctx, decides, rays, inner) is one vertex whose every
// continuation traces `rays` rays and then runs `inner` (the vertices below, if any).
class VertexOwnCostTree : public ::testing::Test {
protected:
    VertexOwnCostTree() : scope(rng, counters) {
        surface.kind = VertexKind::Surface;
        medium.kind = VertexKind::Medium;
    }
    void vertex(const VertexContext& ctx, bool decides, double rays,
                const std::function<void()>& inner = {}) {
        rrsVertex(
            policy, ctx, decides, false, 1e9, scope,
            [&](float) {
                scope.rays += rays;
                if (inner) inner();
                return Rgb(0.0f);
            },
            [](float) { return Rgb(1.0f); });
    }
    const VertexKindCounters& kind(VertexKind k) const { return counters.kinds[size_t(k)]; }

    Pcg32 rng{3, 4};
    RenderCounters counters;
    RrsSampleScope scope;
    FixedFactors policy;
    VertexContext surface, medium;
};

TEST_F(VertexOwnCostTree, OwnCostsCountEveryRayOnceAtTheDecidingVertexAboveIt) {
    scope.rays = 1;  // the camera ray: before any deciding vertex
    // Surface vertex, two continuations of 1 ray each, each reaching a medium vertex whose
    // continuation traces 2 rays and passes a delta vertex (not deciding) that traces 3.
    vertex(surface, true, 1, [&] { vertex(medium, true, 2, [&] { vertex(medium, false, 3); }); });
    const VertexKindCounters& s = kind(VertexKind::Surface);
    const VertexKindCounters& m = kind(VertexKind::Medium);
    EXPECT_EQ(s.vertices, 1u);
    EXPECT_EQ(m.vertices, 2u);  // the delta vertex is not counted
    EXPECT_DOUBLE_EQ(s.costSum, 12.0);
    EXPECT_DOUBLE_EQ(s.ownCostSum, 2.0);
    EXPECT_DOUBLE_EQ(m.costSum, 10.0);
    EXPECT_DOUBLE_EQ(m.ownCostSum, 10.0);  // 2 + 3 each: the delta vertex's rays are theirs
    EXPECT_DOUBLE_EQ(s.ownCostSum + m.ownCostSum, scope.rays - 1.0);
    EXPECT_DOUBLE_EQ(scope.childCost, 12.0);  // what the sample cost after its prefix
}

// A deciding vertex reached through a delta vertex: the delta vertex's rays belong to the
// deciding vertex above it, the inner deciding vertex's to itself.
TEST_F(VertexOwnCostTree, ADecidingVertexBelowADeltaVertexKeepsItsOwnCost) {
    // Surface vertex split in two; each continuation traces 1 ray to a delta vertex, which
    // traces 3 to a medium vertex, whose continuation traces 2.
    vertex(surface, true, 1, [&] { vertex(surface, false, 3, [&] { vertex(medium, true, 2); }); });
    const VertexKindCounters& s = kind(VertexKind::Surface);
    const VertexKindCounters& m = kind(VertexKind::Medium);
    EXPECT_EQ(s.vertices, 1u);
    EXPECT_EQ(m.vertices, 2u);
    EXPECT_DOUBLE_EQ(s.ownCostSum, 8.0);  // (1 + 3) per continuation
    EXPECT_DOUBLE_EQ(m.ownCostSum, 4.0);
    EXPECT_DOUBLE_EQ(s.ownCostSum + m.ownCostSum, scope.rays);
}

// Inside a closed diffuse sphere every camera ray ends at a deciding vertex, so the surface
// vertices' own costs are everything but the camera rays, with splitting and roulette.
const char* kClosedSphere = R"(
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="70"/>
    <transform name="to_world"><lookat origin="0.1, 0.2, 0" target="0.3, 0.2, 1" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="2"/>
    <boolean name="flip_normals" value="true"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
  </shape>
  <shape type="sphere">
    <float name="radius" value="0.3"/>
    <transform name="to_world"><translate x="0.5" y="1.2" z="0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="20"/></emitter>
  </shape>
</scene>)";

TEST(VertexOwnCost, TheRenderJsonSharesAreAllButTheCameraRays) {
    auto scene = test::sceneFromXml(kClosedSphere);
    for (const char* method : {"classic", "ears-rrs"}) {
        SCOPED_TRACE(method);
        const SessionResult r = test::renderScene(*scene, 32, method, 3);
        const nlohmann::json& s = r.stats;
        const nlohmann::json& surface = s["rrs_by_kind"]["surface"];
        const double samples = s["camera_samples"].get<double>();
        const double cameraRays = s["rays"]["camera"].get<double>() / samples;
        EXPECT_DOUBLE_EQ(cameraRays, 1.0);
        const double perSample = s["mean_cost_per_sample"].get<double>();
        EXPECT_NEAR(surface["own_cost_per_camera_sample"].get<double>(), perSample - 1.0,
                    1e-9 * perSample);
        EXPECT_NEAR(surface["cost_share"].get<double>(), (perSample - 1.0) / perSample, 1e-9);
        EXPECT_EQ(s["rrs_by_kind"]["medium"]["cost_share"].get<double>(), 0.0);
    }
    // EARS-RRS did split and roulette, so the shares were kept through both.
    const SessionResult r = test::renderScene(*scene, 32, "ears-rrs", 3);
    EXPECT_GT(r.stats["split_vertices"].get<uint64_t>(), 0u);
    EXPECT_GT(r.stats["roulette_killed_vertices"].get<uint64_t>(), 0u);
}

}  // namespace
}  // namespace ears
