// Integrators specialised on a built-in policy class and the generic instantiation (any
// other RrsPolicy) trace the same paths: a policy that forwards every call to classic RR
// renders the image classic RR renders, bit for bit, in both integrators.
#include <gtest/gtest.h>

#include "render/film.h"
#include "render/integrator.h"
#include "render/render_loop.h"
#include "render_test_util.h"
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

// Not a built-in class, so the factories fall back to the RrsPolicy instantiation.
class ForwardingPolicy final : public RrsPolicy {
public:
    explicit ForwardingPolicy(const RrsPolicy& inner) : inner_(inner) {
        usesAlbedo_ = inner.usesAlbedo();
    }
    std::string name() const override { return "forwarding"; }
    float factor(const VertexContext& ctx) const override { return inner_.factor(ctx); }

private:
    const RrsPolicy& inner_;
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

}  // namespace
}  // namespace ears
