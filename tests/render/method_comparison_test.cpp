// `ears compare`: what each method renders once --rrs-surface / --rrs-medium apply to all of
// them, and the refusal of two methods that would render the same thing (their rows and
// files would be the same).
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/method_comparison.h"
#include "render_test_util.h"

namespace ears {
namespace {

ComparisonOptions withMethods(std::vector<std::string> methods) {
    ComparisonOptions options;
    options.methods = std::move(methods);
    return options;
}

TEST(MethodComparison, OneKindsMethodAppliesToEveryMethod) {
    ComparisonOptions options = withMethods({"classic", "ears-rrs"});
    EXPECT_EQ(comparedMethodName(options, "EARS"), "ears-rrs");  // canonical
    options.session.rrsSurface = "classic";
    EXPECT_EQ(comparedMethodName(options, "classic"), "classic");  // classic/classic
    EXPECT_EQ(comparedMethodName(options, "ears-rrs"), "classic/ears-rrs");
    // A pair is split first: --rrs-surface replaces its surface half.
    EXPECT_EQ(comparedMethodName(options, "adrrs/none"), "classic/none");
    EXPECT_NO_THROW(checkComparedMethods(options));
}

TEST(MethodComparison, MethodsThatRenderTheSameThingAreRefused) {
    // Both kinds fixed: every method would render none/classic.
    ComparisonOptions both = withMethods({"classic", "adrrs", "ears-rrs"});
    both.session.rrsSurface = "none";
    both.session.rrsMedium = "classic";
    try {
        checkComparedMethods(both);
        FAIL() << "expected an input error";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("classic and adrrs would both render none/classic"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("--rrs-surface and --rrs-medium apply to every method"),
                  std::string::npos)
            << message;
    }
    // One method with both: a single row, nothing to confuse.
    both.methods = {"ears-rrs"};
    EXPECT_NO_THROW(checkComparedMethods(both));
    // Two spellings of one method, and a pair made equal by --rrs-medium.
    EXPECT_THROW(checkComparedMethods(withMethods({"ears-rrs", "EARS"})), InputError);
    ComparisonOptions medium = withMethods({"classic/ears-rrs", "classic/adrrs"});
    medium.session.rrsMedium = "none";
    EXPECT_THROW(checkComparedMethods(medium), InputError);
}

TEST(MethodComparison, TheRenderJsonNamesEachKindsMethod) {
    auto scene = test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="volpath"/>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="2"/><integer name="height" value="2"/></film>
  </sensor>
  <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="1"/></medium>
  <shape type="sphere"><bsdf type="null"/><ref name="interior" id="fog"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)");
    SessionOptions options;
    options.spp = 1;
    options.rrs = "classic";
    options.rrsMedium = "none";
    const SessionResult pair = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(pair.stats["rrs"], "classic/none");
    EXPECT_EQ(pair.stats["rrs_surface"], "classic");
    EXPECT_EQ(pair.stats["rrs_medium"], "none");
    options.rrsMedium.reset();
    const SessionResult one = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(one.stats["rrs"], "classic");
    EXPECT_EQ(one.stats["rrs_surface"], "classic");
    EXPECT_EQ(one.stats["rrs_medium"], "classic");
}

}  // namespace
}  // namespace ears
