// Parameter values as scene files write them: rgb/srgb/spectrum forms, points, numbers,
// read back through Properties lookups.
#include <cmath>

#include "core/image.h"
#include "loader_fixture.h"
#include "scene/loader/properties_impl.h"
#include "scene/loader/value_text.h"

namespace ears::test {

TEST(LoaderValueText, ParsesNumbersListsAndBooleans) {
    EXPECT_EQ(parseNumber(" .5 "), 0.5);
    EXPECT_EQ(parseNumber("-2e1"), -20.0);
    EXPECT_FALSE(parseNumber("abc"));
    EXPECT_FALSE(parseNumber("1.5x"));
    EXPECT_FALSE(parseNumber(""));
    const auto list = parseNumberList("1, 2 3,4");
    ASSERT_TRUE(list);
    EXPECT_EQ(*list, (std::vector<double>{1, 2, 3, 4}));
    EXPECT_FALSE(parseNumberList("1, x"));
    EXPECT_EQ(parseBoolean("TRUE"), true);
    EXPECT_EQ(parseBoolean("false"), false);
    EXPECT_FALSE(parseBoolean("yes"));
}

TEST_F(LoaderTest, ColourFormsAreConverted) {
    // A checkerboard with both colours equal returns that colour, which makes the texture
    // a probe for how the loader read a colour value.
    const auto probe = [this](const std::string& element) {
        const auto scene = load(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">)" +
                                element + R"(</texture></bsdf></shape></scene>)");
        return scene->shapes[0]->bsdf->albedo(BsdfQuery{Vec2(0.25f, 0.25f)});
    };
    const Rgb a = probe(
        R"(<rgb name="color0" value="0.1, 0.2, 0.3"/><rgb name="color1" value="0.1 0.2 0.3"/>)");
    EXPECT_NEAR(a.r, 0.1f, 1e-6f);
    EXPECT_NEAR(a.g, 0.2f, 1e-6f);
    EXPECT_NEAR(a.b, 0.3f, 1e-6f);
    const Rgb b =
        probe(R"(<srgb name="color0" value="0.5"/><srgb name="color1" value="#808080"/>)");
    EXPECT_NEAR(b.r, srgbToLinear(0.5f), 3e-3f);
    const Rgb c =
        probe(R"(<spectrum name="color0" value="0.25"/><float name="color1" value="0.25"/>)");
    EXPECT_NEAR(c.g, 0.25f, 1e-6f);
}

TEST(LoaderProperties, LookupsAcceptEitherDialectAndMarkUse) {
    Properties props("bsdf", "test", {"f.xml", 4});
    Param alpha;
    alpha.name = "alpha";
    alpha.tag = "float";
    alpha.kind = ParamKind::Float;
    alpha.number = 0.25;
    alpha.text = "0.25";
    alpha.rgb = Rgb(0.25f);
    props.impl().addParam(alpha);
    Param ior;
    ior.name = "intIOR";
    ior.tag = "string";
    ior.kind = ParamKind::String;
    ior.text = "water";
    props.impl().addParam(ior);
    EXPECT_TRUE(props.has({"int_ior", "intIOR"}));
    EXPECT_FALSE(props.has({"beta"}));
    EXPECT_FLOAT_EQ(props.getFloat({"alpha"}), 0.25f);
    EXPECT_EQ(props.getString({"int_ior", "intIOR"}, ""), "water");
    EXPECT_EQ(props.getRgb({"alpha"}, Rgb()), Rgb(0.25f));
    EXPECT_EQ(props.getInt({"count"}, 7), 7);
    try {
        props.getFloat({"intIOR"}, 1.0f);
        ADD_FAILURE() << "a string that is not a number must not read as a float";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("f.xml:"), std::string::npos) << m;
        EXPECT_NE(m.find("'water'"), std::string::npos) << m;
    }
    try {
        props.getFloat({"missing"});
        ADD_FAILURE() << "a required parameter must be reported missing";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("missing required float parameter 'missing'"),
                  std::string::npos);
    }
}

}  // namespace ears::test
