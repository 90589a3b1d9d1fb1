// Each kind of input error names the file, the line, the element and what was expected.
#include "loader_fixture.h"
#include "media/dense_grid.h"
#include "media/vol_grid.h"
#include "scene/factories.h"

namespace ears::test {

namespace {
bool has(const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
}
}  // namespace

TEST_F(LoaderTest, MalformedXmlNamesFileAndLine) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n  <shape type=\"cube\">\n"
        "  </shap>\n</scene>\n");
    EXPECT_TRUE(has(e, path("scene.xml") + ":3:")) << e;
    EXPECT_TRUE(has(e, "malformed XML")) << e;
}

// A version whose major number is huge, negative or fractional is refused (a huge one once
// reached an undefined int conversion: tests/fuzz/crashes/xml_loader/).
TEST_F(LoaderTest, ImplausibleVersionIsAnError) {
    for (const std::string version :
         {"2222222222222222222222.0.0", "1e300.0", "-3.0.0", "1e-3.0"}) {
        const std::string e = loadError("<scene version=\"" + version + "\">\n</scene>\n");
        EXPECT_TRUE(has(e, "scene.xml:1:")) << version << ": " << e;
        EXPECT_TRUE(has(e, "expected a version like 0.5.0")) << version << ": " << e;
    }
}

TEST_F(LoaderTest, UnknownPluginTypeListsKnownTypes) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n"
        "  <shape type=\"cube\">\n"
        "    <bsdf type=\"foo\"/>\n"
        "  </shape>\n</scene>\n");
    EXPECT_TRUE(has(e, "scene.xml:3:")) << e;
    EXPECT_TRUE(has(e, "<bsdf type=\"foo\">")) << e;
    EXPECT_TRUE(has(e, "diffuse")) << e;  // one of the known types

    const std::string s = loadError("<scene version=\"3.0.0\">\n<shape type=\"teapot\"/></scene>");
    EXPECT_TRUE(has(s, "scene.xml:2:")) << s;
    for (const std::string& known : knownShapeTypes()) EXPECT_TRUE(has(s, known)) << s;

    const std::string i = loadError(
        "<scene version=\"3.0.0\"><integrator type=\"bdpt\"/><shape type=\"cube\"/></scene>");
    EXPECT_TRUE(has(i, "bdpt")) << i;
    EXPECT_TRUE(has(i, "recursive_path")) << i;

    const std::string t =
        loadError(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
        <texture type="noise" name="reflectance"/></bsdf></shape></scene>)");
    EXPECT_TRUE(has(t, "checkerboard")) << t;
}

TEST_F(LoaderTest, MissingMeshFileNamesThePathsTried) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n"
        "<string name=\"filename\" value=\"nothere.obj\"/>\n"
        "</shape></scene>");
    EXPECT_TRUE(has(e, "scene.xml:2:")) << e;
    EXPECT_TRUE(has(e, "nothere.obj")) << e;
    EXPECT_TRUE(has(e, path("nothere.obj"))) << e;
}

TEST_F(LoaderTest, MissingTextureFileIsAnError) {
    const std::string e =
        loadError(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="gone.png"/>
        </texture></bsdf></shape></scene>)");
    EXPECT_TRUE(has(e, "gone.png")) << e;
    EXPECT_TRUE(has(e, "<texture type=\"bitmap\">")) << e;
}

TEST_F(LoaderTest, MalformedNumbersNameTheParameter) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n<shape type=\"cube\">\n"
        "<bsdf type=\"roughconductor\">\n"
        "  <float name=\"alpha\" value=\"abc\"/>\n"
        "</bsdf></shape></scene>");
    EXPECT_TRUE(has(e, "scene.xml:4:")) << e;
    EXPECT_TRUE(has(e, "expected a number in float 'alpha', got 'abc'")) << e;
    EXPECT_TRUE(has(e, "<bsdf type=\"roughconductor\">")) << e;

    const std::string i = loadError(R"(<scene version="3.0.0"><sensor type="perspective">
        <sampler type="independent"><integer name="sample_count" value="1.5"/></sampler>
        </sensor><shape type="cube"/></scene>)");
    EXPECT_TRUE(has(i, "sample_count")) << i;
    // An integer too large for an integer says so, not that it is no integer.
    const std::string big = loadError(R"(<scene version="3.0.0"><sensor type="perspective">
        <sampler type="independent"><integer name="sample_count" value="99999999999"/></sampler>
        </sensor><shape type="cube"/></scene>)");
    EXPECT_TRUE(
        has(big,
            "expected an integer from -2147483647 to 2147483647 (too large for an integer), got "
            "'99999999999'"))
        << big;

    const std::string r =
        loadError(R"(<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse">
        <rgb name="reflectance" value="0.1, 0.2"/></bsdf></shape></scene>)");
    EXPECT_TRUE(has(r, "reflectance")) << r;
    EXPECT_TRUE(has(r, "0.1, 0.2")) << r;

    const std::string t = loadError(R"(<scene version="3.0.0"><sensor type="perspective">
        <transform name="to_world"><translate x="one"/></transform></sensor></scene>)");
    EXPECT_TRUE(has(t, "expected a number in translate 'x', got 'one'")) << t;

    const std::string s =
        loadError(R"(<scene version="0.5.0"><shape type="cube"><bsdf type="diffuse">
        <spectrum name="reflectance" value="400:0.5, 500"/></bsdf></shape></scene>)");
    EXPECT_TRUE(has(s, "wavelength:value")) << s;
}

// Non-finite numbers are input errors wherever a number is read: a NaN in the camera's
// look-at used to abort inside Embree, and NaN or inf radiance, reflectance and positions
// rendered a wrong image with exit 0 (issue 12).
TEST_F(LoaderTest, NonFiniteNumbersAreErrorsNamingTheParameter) {
    const std::string camera = loadError(R"(<scene version="3.0.0"><sensor type="perspective">
        <transform name="to_world"><lookat origin="0, nan, 4" target="0, 0, 0"/></transform>
        </sensor><shape type="cube"/></scene>)");
    EXPECT_TRUE(has(camera, "origin")) << camera;
    EXPECT_TRUE(has(camera, "nan")) << camera;
    const std::string translate = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <transform name="to_world"><translate x="inf"/></transform></shape></scene>)");
    EXPECT_TRUE(has(translate, "expected a number in translate 'x', got 'inf'")) << translate;
    const std::string overflow = loadError(R"(<scene version="3.0.0"><shape type="sphere">
        <float name="radius" value="1e400"/></shape></scene>)");
    EXPECT_TRUE(has(overflow, "radius")) << overflow;
    const std::string radiance = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <emitter type="area"><rgb name="radiance" value="1, NaN, 1"/></emitter></shape></scene>)");
    EXPECT_TRUE(has(radiance, "radiance")) << radiance;
    EXPECT_TRUE(has(radiance, "scene.xml:2:")) << radiance;
    const std::string matrix = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 -nan"/></transform>
        </shape></scene>)");
    EXPECT_TRUE(has(matrix, "matrix")) << matrix;
    const std::string point = loadError(R"(<scene version="3.0.0">
        <emitter type="point"><point name="position" x="0" y="inf" z="0"/></emitter>
        <shape type="cube"/></scene>)");
    EXPECT_TRUE(has(point, "position")) << point;
    // Finite as a double but not as a float (the scene's values are floats), alone and as
    // a product of two steps that are each in range.
    const std::string beyondFloat = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <transform name="to_world"><translate x="1e39"/></transform></shape></scene>)");
    EXPECT_TRUE(has(beyondFloat, "expected a number in translate 'x', got '1e39'")) << beyondFloat;
    const std::string product = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <transform name="to_world"><scale value="1e20"/><scale value="1e20"/></transform>
        </shape></scene>)");
    EXPECT_TRUE(has(product, "beyond the float range")) << product;
    EXPECT_TRUE(has(product, "<scale")) << product;
    // A zero scale has no inverse: an error at the element (it was a bare "singular
    // matrix" with no location).
    const std::string zero = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <transform name="to_world"><scale x="0"/></transform></shape></scene>)");
    EXPECT_TRUE(has(zero, "expected non-zero scale factors")) << zero;
    EXPECT_TRUE(has(zero, "scene.xml:2:")) << zero;
}

// The other values the issue lists: a NaN or inf in each is an error naming the parameter.
TEST_F(LoaderTest, NonFiniteValuesOfEveryKindAreErrors) {
    const std::pair<const char*, const char*> cases[] = {
        {R"(<shape type="sphere"><point name="center" x="0" y="nan" z="0"/></shape>)", "center"},
        {R"(<shape type="cube"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, inf, 0.5"/>
            </bsdf></shape>)",
         "reflectance"},
        {R"(<shape type="cube"><bsdf type="diffuse"><spectrum name="reflectance" value="nan"/>
            </bsdf></shape>)",
         "reflectance"},
        {R"(<shape type="cube"><bsdf type="mask"><float name="opacity" value="nan"/>
            <bsdf type="diffuse"/></bsdf></shape>)",
         "opacity"},
        {R"(<shape type="cube"><bsdf type="blendbsdf"><float name="weight" value="-inf"/>
            <bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf></shape>)",
         "weight"},
        {R"(<emitter type="point"><rgb name="intensity" value="1e39"/></emitter><shape type="cube"/>)",
         "intensity"},
    };
    for (const auto& [body, parameter] : cases) {
        const std::string e =
            loadError(std::string(R"(<scene version="3.0.0">)") + body + "</scene>");
        EXPECT_TRUE(has(e, parameter)) << body << "\n" << e;
        EXPECT_TRUE(has(e, "scene.xml:")) << e;
    }
}

TEST_F(LoaderTest, DanglingReferenceNamesTheId) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n<shape type=\"cube\">\n"
        "  <ref id=\"nosuchbsdf\"/>\n</shape></scene>");
    EXPECT_TRUE(has(e, "scene.xml:3:")) << e;
    EXPECT_TRUE(has(e, "'nosuchbsdf'")) << e;
    EXPECT_TRUE(has(e, "<shape type=\"cube\">")) << e;
    const std::string m = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <ref name="interior" id="fog"/></shape></scene>)");
    EXPECT_TRUE(has(m, "'fog'")) << m;
}

TEST_F(LoaderTest, UndefinedVariableIsAnError) {
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n<integrator type=\"$which\"/>"
        "</scene>");
    EXPECT_TRUE(has(e, "scene.xml:2:")) << e;
    EXPECT_TRUE(has(e, "$which")) << e;
}

TEST_F(LoaderTest, StructuralErrors) {
    EXPECT_TRUE(has(loadError("<notascene/>"), "<scene>"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><bsdf type="diffuse" id="a"/>
        <bsdf type="diffuse" id="a"/></scene>)"),
                    "duplicate id 'a'"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><shape type="cube"><float value="1"/>
        </shape></scene>)"),
                    "name"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><shape type="cube"><wibble/>
        </shape></scene>)"),
                    "<wibble>"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><shape type="cube">
        <spectrum name="reflectance" filename="x.spd"/></shape></scene>)"),
                    "spectrum files not supported"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><include filename="none.xml"/></scene>)"),
                    "none.xml"));
    EXPECT_TRUE(has(loadError(R"(<scene version="3.0.0"><sensor type="orthographic"/></scene>)"),
                    "perspective"));
    EXPECT_THROW(loadScene(path("does_not_exist.xml")), InputError);
}

// Integrator values that no command line option mends are errors naming the parameter;
// the limits of the range are accepted.
TEST_F(LoaderTest, IntegratorValuesOutOfRangeNameTheParameter) {
    struct Case {
        std::string element, expected;
    };
    const std::vector<Case> cases = {
        {R"(<float name="budget" value="-1"/>)", "budget"},
        {R"(<float name="budget" value="1e30"/>)", "budget"},
        {R"(<integer name="outlierRejection" value="-5"/>)", "outlierRejection"},
    };
    for (const Case& c : cases) {
        const std::string e =
            loadError("<scene version=\"3.0.0\">\n<integrator type=\"path\">\n  " + c.element +
                      "\n</integrator>\n</scene>\n");
        EXPECT_TRUE(has(e, "scene.xml:3:")) << c.element << ": " << e;  // the parameter's line
        EXPECT_TRUE(has(e, c.expected)) << c.element << ": " << e;
        EXPECT_TRUE(has(e, "expected")) << c.element << ": " << e;
    }
    for (const std::string element :
         {R"(<float name="budget" value="0"/>)", R"(<float name="budget" value="1e9"/>)",
          R"(<integer name="outlierRejection" value="-1"/>)",
          R"(<integer name="max_depth" value="100000"/>)"}) {
        const std::string xml = "<scene version=\"3.0.0\">\n<integrator type=\"path\">\n  " +
                                element + "\n</integrator>\n</scene>\n";
        EXPECT_NO_THROW(loadScene(write("ok.xml", xml))) << element;
    }
}

// A grid medium gets a homogeneous medium's checks over its whole field: an albedo outside
// [0, 1] or a negative radiance was clamped or read as 0, an extinction that overflows hung
// the start-up.
TEST_F(LoaderTest, GridMediumValuesOutOfRangeAreErrors) {
    struct Case {
        std::string parameters, expected;
    };
    const std::vector<Case> cases = {
        {R"(<rgb name="albedo" value="1.5"/>)", "'albedo'"},
        {R"(<volume name="albedo" type="constvolume"><rgb name="value" value="1.2"/></volume>)",
         "'albedo'"},
        {R"(<rgb name="radiance" value="-2"/>)", "'radiance'"},
        {R"(<rgb name="radiance" value="3e38"/><float name="emission_scale" value="10"/>)",
         "'radiance'"},
        {R"(<volume name="sigma_t" type="constvolume"><float name="value" value="3e38"/></volume>
            <float name="scale" value="10"/>)",
         "overflows"},
    };
    for (const Case& c : cases) {
        const std::string e =
            loadError("<scene version=\"3.0.0\">\n<medium type=\"heterogeneous\" id=\"m\">\n  " +
                      c.parameters + "\n</medium>\n</scene>\n");
        // The parameter's line, or the medium's for a nested <volume>.
        EXPECT_TRUE(has(e, "scene.xml:3:") || has(e, "scene.xml:2:")) << c.parameters << ": " << e;
        EXPECT_TRUE(has(e, c.expected)) << c.parameters << ": " << e;
    }
}

// An error about a parameter the scene wrote under another dialect's name (Mitsuba 0.5's
// `densityMultiplier` for `scale`, `sigmaT` for `sigma_t`, `Le` for `radiance`) names it as
// written, at its line.
TEST_F(LoaderTest, ErrorsNameAParameterAsTheSceneSpeltIt) {
    struct Case {
        std::string medium, parameter, expected;
    };
    const std::vector<Case> cases = {
        {"homogeneous", R"(<float name="densityMultiplier" value="-1"/>)", "'densityMultiplier'"},
        {"homogeneous", R"(<rgb name="sigmaT" value="-1"/>)", "'sigmaT'"},
        {"homogeneous", R"(<rgb name="Le" value="-1"/>)", "'Le'"},
        {"heterogeneous", R"(<float name="densityMultiplier" value="-1"/>)", "'densityMultiplier'"},
        {"heterogeneous", R"(<rgb name="Le" value="-1"/>)", "'Le'"},
    };
    for (const Case& c : cases) {
        const std::string e =
            loadError("<scene version=\"3.0.0\">\n<medium type=\"" + c.medium + "\" id=\"m\">\n  " +
                      c.parameter + "\n</medium>\n</scene>\n");
        EXPECT_TRUE(has(e, "scene.xml:3:")) << c.parameter << ": " << e;
        EXPECT_TRUE(has(e, "parameter " + c.expected)) << c.parameter << ": " << e;
    }
}

// A gridvolume's error says where once.
TEST_F(LoaderTest, GridVolumeErrorsNameTheLocationOnce) {
    const std::string vol = path("one.vol");
    writeVolFile(vol, DenseGrid(1, 1, 1, 1, std::vector<float>{1.0f}),
                 Bounds3{Vec3(0.0f), Vec3(1.0f)});
    const std::string e = loadError(
        "<scene version=\"3.0.0\">\n<medium type=\"heterogeneous\" id=\"m\">\n"
        "<volume name=\"density\" type=\"gridvolume\">\n"
        "  <string name=\"filename\" value=\"" +
        vol +
        "\"/>\n"
        "  <point name=\"min\" x=\"1\" y=\"0\" z=\"0\"/><point name=\"max\" x=\"0\" y=\"1\" "
        "z=\"1\"/>\n"
        "</volume>\n</medium>\n</scene>\n");
    EXPECT_TRUE(has(e, "'max' must exceed 'min'")) << e;
    const std::string where = path("scene.xml") + ":3:";
    ASSERT_TRUE(has(e, where)) << e;
    EXPECT_EQ(e.find(where), e.rfind(where)) << "the location twice: " << e;
}

}  // namespace ears::test
