// --ears-start-depth (SessionOptions::earsStartDepth): below that depth EARS does not decide,
// at surface and at medium vertices alike; from it on it does. The default is 2, 1 gives the
// authors' decisions at the first vertex. The depth is recorded in the render's JSON, and a
// depth below 1 is an input error.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render_test_util.h"

namespace ears {
namespace {

// A foggy sphere on a diffuse floor under a small light: camera paths meet a medium vertex
// or a surface vertex first, and both kinds recur at depths 2 and 3.
const char* kFoggySphere = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 1, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="1.5"/><rgb name="albedo" value="0.8"/>
  </medium>
  <shape type="sphere"><float name="radius" value="1"/><bsdf type="null"/><ref name="interior" id="fog"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/><translate y="-1"/></transform>
    <bsdf type="diffuse"/>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="20"/></emitter>
  </shape>
</scene>)";

double meanFactorAt(const nlohmann::json& stats, const char* kind, int depth) {
    return stats["rrs_by_kind"][kind]["by_depth"][size_t(depth - 1)]["mean_factor"].get<double>();
}

uint64_t verticesAt(const nlohmann::json& stats, const char* kind, int depth) {
    return stats["rrs_by_kind"][kind]["by_depth"][size_t(depth - 1)]["vertices"].get<uint64_t>();
}

TEST(EarsStartDepth, NoDecisionBelowTheStartDepthAtEitherKind) {
    auto scene = test::sceneFromXml(kFoggySphere);
    SessionOptions options;
    options.spp = 256;
    options.rrs = "ears-rrs";
    options.seed = 3;
    const SessionResult later = runRenderSession(*scene, options, nullptr);  // the default
    options.earsStartDepth = 1;
    const SessionResult authors = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(authors.stats["ears_start_depth"].get<int>(), 1);
    EXPECT_EQ(later.stats["ears_start_depth"].get<int>(), 2);
    for (const char* kind : {"surface", "medium"}) {
        for (int depth = 1; depth <= 2; ++depth) {
            ASSERT_GT(verticesAt(authors.stats, kind, depth), 1000u) << kind << " " << depth;
            ASSERT_GT(verticesAt(later.stats, kind, depth), 1000u) << kind << " " << depth;
        }
        // From depth 1 the learned factors differ from 1 at the first vertex; from depth 2
        // every first vertex continues exactly once, and the second ones are decided.
        EXPECT_NE(meanFactorAt(authors.stats, kind, 1), 1.0) << kind;
        EXPECT_EQ(meanFactorAt(later.stats, kind, 1), 1.0) << kind;
        EXPECT_NE(meanFactorAt(later.stats, kind, 2), 1.0) << kind;
    }
}

TEST(EarsStartDepth, ADepthBelowOneIsAnInputError) {
    auto scene = test::sceneFromXml(kFoggySphere);
    SessionOptions options;
    options.spp = 4;
    options.rrs = "ears-rrs";
    options.earsStartDepth = 0;
    EXPECT_THROW(runRenderSession(*scene, options, nullptr), InputError);
}

}  // namespace
}  // namespace ears
