// Integrators specialised on a built-in policy class and the generic instantiation (any
// other RrsPolicy) trace the same paths: a policy that forwards every call to classic RR,
// or to EARS-RRS through the learning loop, renders the image the policy itself renders,
// bit for bit, in both integrators.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <string>
#include <typeinfo>

#include "render/film.h"
#include "render/integrator.h"
#include "render/learning_render.h"
#include "render/render_loop.h"
#include "render_test_util.h"
#include "rrs/ears_policy.h"
#include "rrs/policy.h"

namespace ears {
namespace {

const char* kScene = R"(
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="0, 0.5, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/><translate y="-0.5"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf>
  </shape>
  <shape type="sphere"><float name="radius" value="0.5"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
</scene>)";

// Not a built-in class, so the factories fall back to the RrsPolicy instantiation; every
// call goes to `inner` (the albedo flag is refreshed when the inner policy's may change).
class ForwardingPolicy final : public RrsPolicy {
public:
    explicit ForwardingPolicy(RrsPolicy& inner) : inner_(inner) {
        usesAlbedo_ = inner.usesAlbedo();
    }
    std::string name() const override { return "forwarding"; }
    float factor(const VertexContext& ctx) const override { return inner_.factor(ctx); }
    bool learns() const override { return inner_.learns(); }
    bool needsPixelEstimate() const override { return inner_.needsPixelEstimate(); }
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override {
        inner_.record(ctx, lrSum, lrSumSq, cost, n);
    }
    int64_t prepareVertex(VertexKind kind, const Vec3& position, const Vec3& direction,
                          int directionResolution) const override {
        return inner_.prepareVertex(kind, position, direction, directionResolution);
    }
    void beginIteration(int iteration) override {
        inner_.beginIteration(iteration);
        usesAlbedo_ = inner_.usesAlbedo();
    }
    void endIteration(double imageFactor) override { inner_.endIteration(imageFactor); }
    bool pretraining() const override { return inner_.pretraining(); }
    float shadowRouletteEdge(VertexKind kind) const override {
        return inner_.shadowRouletteEdge(kind);
    }
    const StatisticsCache* statisticsCache() const override { return inner_.statisticsCache(); }

private:
    RrsPolicy& inner_;
};

Image render(const Scene& scene, RrsPolicy& policy, bool volpath) {
    PathSettings settings;
    settings.maxDepth = 12;
    const auto integrator = volpath ? makeVolPathIntegrator(scene, policy, settings)
                                    : makePathIntegrator(scene, policy, settings);
    Film film(scene.film.regionWidth(), scene.film.regionHeight(), false);
    RenderBudget budget;
    budget.spp = 8;
    PassOptions options;
    options.seed = 7;
    renderPasses(scene, *integrator, film, budget, options, nullptr, {});
    return film.mean();
}

TEST(PolicySpecialisation, GenericAndSpecialisedIntegratorsRenderTheSameImage) {
    const auto scene = test::sceneFromXml(kScene);
    ClassicRrPolicy classic(2);  // roulette from the second vertex, so RR decides often
    ForwardingPolicy forwarding(classic);
    for (bool volpath : {false, true}) {
        const Image specialised = render(*scene, classic, volpath);
        const Image generic = render(*scene, forwarding, volpath);
        double total = 0;
        for (size_t i = 0; i < specialised.pixels().size(); ++i) {
            const Rgb a = specialised.pixels()[i], b = generic.pixels()[i];
            ASSERT_EQ(a.r, b.r) << "pixel " << i << (volpath ? " (volpath)" : " (path)");
            ASSERT_EQ(a.g, b.g) << "pixel " << i;
            ASSERT_EQ(a.b, b.b) << "pixel " << i;
            total += a.average();
        }
        EXPECT_GT(total, 0.0);  // the scene is lit: the comparison is not of black images
    }
}

// The dispatch itself: each built-in policy gets the instantiation on its own class (the
// type's name carries the template argument), anything else the generic one.
TEST(PolicySpecialisation, BuiltInPoliciesGetTheirOwnInstantiation) {
    const auto scene = test::sceneFromXml(kScene);
    RrsParams params;
    params.sceneBounds = scene->bounds();
    ClassicRrPolicy classic(2);
    EarsPolicy ears(params, true);
    ForwardingPolicy forwarding(classic);
    const auto typeName = [&](RrsPolicy& policy, bool volpath) {
        const auto integrator = volpath ? makeVolPathIntegrator(*scene, policy, PathSettings{})
                                        : makePathIntegrator(*scene, policy, PathSettings{});
        const Integrator& ref = *integrator;
        return std::string(typeid(ref).name());
    };
    for (bool volpath : {false, true}) {
        EXPECT_NE(typeName(classic, volpath).find("ClassicRrPolicy"), std::string::npos);
        EXPECT_NE(typeName(ears, volpath).find("EarsPolicy"), std::string::npos);
        const std::string generic = typeName(forwarding, volpath);
        EXPECT_NE(generic.find("RrsPolicy"), std::string::npos) << generic;
        EXPECT_EQ(generic.find("ClassicRrPolicy"), std::string::npos) << generic;
    }
}

// A learning policy: the whole learning loop (pre-training, cache rebuilds, the inlined
// lookup, factor and splat) through the specialised and the generic integrator. One
// thread, so that the cache's sums and so the decisions do not depend on the order in
// which threads add their splats.
TEST(PolicySpecialisation, LearningRendersMatchThroughEitherIntegrator) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    const auto scene = test::sceneFromXml(kScene);
    RrsParams params;
    params.sceneBounds = scene->bounds();
    params.rrDepth = 2;
    params.minDecisionSamples = 0;  // decide from the few samples of this small render
    const auto renderWith = [&](RrsPolicy& policy, bool volpath) {
        PathSettings settings;
        settings.maxDepth = 12;
        const auto integrator = volpath ? makeVolPathIntegrator(*scene, policy, settings)
                                        : makePathIntegrator(*scene, policy, settings);
        LearningBudget budget;
        budget.spp = 12;  // 3 pre-training iterations, then 9 learning ones
        PassOptions options;
        options.seed = 3;
        return renderLearning(*scene, *integrator, policy, budget, options, 0, nullptr, {});
    };
    for (bool volpath : {false, true}) {
        EarsPolicy direct(params, true), inner(params, true);
        ForwardingPolicy forwarding(inner);
        const LearningResult a = renderWith(direct, volpath);
        const LearningResult b = renderWith(forwarding, volpath);
        ASSERT_EQ(a.iterations.size(), b.iterations.size());
        EXPECT_GT(a.run.counters.splitVertices(), 0u);  // EARS decided something
        for (size_t i = 0; i < a.merged.pixels().size(); ++i) {
            const Rgb x = a.merged.pixels()[i], y = b.merged.pixels()[i];
            ASSERT_EQ(x.r, y.r) << "pixel " << i << (volpath ? " (volpath)" : " (path)");
            ASSERT_EQ(x.g, y.g) << "pixel " << i;
            ASSERT_EQ(x.b, y.b) << "pixel " << i;
        }
    }
}

}  // namespace
}  // namespace ears
