// Scene loading in both Mitsuba dialects: plugin families, settings, variables, includes,
// search paths and transforms.
#include <cmath>

#include "loader_fixture.h"
#include "scene/scene.h"

namespace ears::test {

namespace {

// Mitsuba 0.5 (camelCase) scene exercising every plugin family the loader reads itself.
const char* kScene05 = R"(<?xml version="1.0"?>
<scene version="0.5.0">
  <integrator type="recursive_path">
    <integer name="maxDepth" value="40"/>
    <integer name="rrDepth" value="3"/>
    <string name="rrsStrategy" value="EARS"/>
    <float name="budget" value="12.5"/>
    <float name="splittingMin" value="0.1"/>
    <float name="splittingMax" value="8"/>
    <integer name="outlierRejection" value="7"/>
    <boolean name="hideEmitters" value="true"/>
  </integrator>
  <sensor type="perspective">
    <string name="fovAxis" value="smaller"/>
    <float name="fov" value="30"/>
    <float name="nearClip" value="0.5"/>
    <float name="farClip" value="500"/>
    <transform name="toWorld">
      <lookAt origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/>
    </transform>
    <sampler type="independent">
      <integer name="sampleCount" value="16"/>
      <integer name="seed" value="3"/>
    </sampler>
    <film type="hdrfilm">
      <integer name="width" value="64"/>
      <integer name="height" value="32"/>
      <integer name="cropOffsetX" value="8"/>
      <integer name="cropOffsetY" value="4"/>
      <integer name="cropWidth" value="16"/>
      <integer name="cropHeight" value="8"/>
      <rfilter type="box"/>
    </film>
  </sensor>
  <bsdf type="diffuse" id="grey">
    <rgb name="reflectance" value="0.25, 0.5, 0.75"/>
  </bsdf>
  <shape type="obj">
    <string name="filename" value="tri.obj"/>
    <ref id="grey"/>
  </shape>
  <shape type="sphere">
    <point name="center" x="1" y="2" z="3"/>
    <float name="radius" value="0.5"/>
    <emitter type="area">
      <spectrum name="radiance" value="2"/>
    </emitter>
  </shape>
  <shape type="rectangle" id="floor">
    <transform name="toWorld"><scale value="3"/></transform>
  </shape>
  <shape type="cube"/>
  <shape type="disk"><boolean name="flipNormals" value="true"/></shape>
</scene>)";

// The same content in the Mitsuba 3 dialect (snake_case, value= vectors).
const char* kScene3 = R"(<scene version="3.0.0">
  <integrator type="volpath">
    <integer name="max_depth" value="6"/>
    <integer name="rr_depth" value="2"/>
    <boolean name="hide_emitters" value="false"/>
  </integrator>
  <sensor type="perspective">
    <string name="fov_axis" value="y"/>
    <float name="fov" value="45"/>
    <float name="near_clip" value="1"/>
    <float name="far_clip" value="100"/>
    <transform name="to_world">
      <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
    </transform>
    <sampler type="independent"><integer name="sample_count" value="8"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="40"/>
      <integer name="height" value="30"/>
      <integer name="crop_offset_x" value="1"/>
      <integer name="crop_offset_y" value="2"/>
      <integer name="crop_width" value="10"/>
      <integer name="crop_height" value="20"/>
    </film>
  </sensor>
  <texture type="checkerboard" id="checks">
    <rgb name="color0" value="0.1"/>
    <rgb name="color1" value="0.9"/>
  </texture>
  <shape type="obj">
    <string name="filename" value="tri.obj"/>
    <bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>
  </shape>
  <shape type="sphere">
    <point name="center" value="1, 2, 3"/>
    <float name="radius" value="0.5"/>
    <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
</scene>)";

}  // namespace

TEST_F(LoaderTest, ReadsMitsuba05SceneSettingsAndObjects) {
    write("tri.obj", kTriangleObj);
    const auto scene = load(kScene05);
    const IntegratorSettings& in = scene->integrator;
    EXPECT_EQ(in.type, "recursive_path");
    EXPECT_FALSE(in.typeWasDefaulted);
    EXPECT_EQ(in.maxDepth, 40);
    EXPECT_EQ(in.rrDepth, 3);
    EXPECT_EQ(in.rrsStrategy, "EARS");
    EXPECT_FLOAT_EQ(in.budgetSeconds, 12.5f);
    EXPECT_FLOAT_EQ(in.splittingMin, 0.1f);
    EXPECT_FLOAT_EQ(in.splittingMax, 8.0f);
    EXPECT_EQ(in.outlierRejection, 7);
    EXPECT_TRUE(in.hideEmitters);

    EXPECT_EQ(scene->cameraDesc.fovAxis, FovAxis::Smaller);
    EXPECT_FLOAT_EQ(scene->cameraDesc.fovDegrees, 30.0f);
    EXPECT_FLOAT_EQ(scene->cameraDesc.nearClip, 0.5f);
    EXPECT_FLOAT_EQ(scene->cameraDesc.farClip, 500.0f);
    const Vec3 camPos = scene->cameraDesc.toWorld.applyPoint(Vec3(0.0f));
    EXPECT_NEAR(camPos.z, -5.0f, 1e-6f);
    const Vec3 camDir = scene->cameraDesc.toWorld.applyVector(Vec3(0, 0, 1));
    EXPECT_NEAR(camDir.z, 1.0f, 1e-6f);

    EXPECT_EQ(scene->sampler.sampleCount, 16);
    EXPECT_EQ(scene->sampler.seed, 3u);
    EXPECT_EQ(scene->film.width, 64);
    EXPECT_EQ(scene->film.height, 32);
    EXPECT_EQ(scene->film.cropX, 8);
    EXPECT_EQ(scene->film.cropY, 4);
    EXPECT_EQ(scene->film.cropWidth, 16);
    EXPECT_EQ(scene->film.cropHeight, 8);
    EXPECT_EQ(scene->film.filter.type, "box");

    ASSERT_EQ(scene->shapes.size(), 5u);
    for (const ShapeRef& s : scene->shapes) EXPECT_NE(s->bsdf, nullptr) << s->name;
    EXPECT_EQ(scene->shapes[0]->name, "tri.obj");
    EXPECT_EQ(scene->shapes[2]->name, "floor");
    // The sphere's area light is in the scene's emitter list and bound to the sphere.
    ASSERT_EQ(scene->emitters.size(), 1u);
    EXPECT_EQ(scene->shapes[1]->emitter, scene->emitters[0]);
    const Bounds3 sphereBounds = scene->shapes[1]->bounds();
    EXPECT_NEAR(sphereBounds.center().y, 2.0f, 1e-4f);
    // The rectangle scaled by 3 spans [-3, 3] in x and y.
    EXPECT_NEAR(scene->shapes[2]->bounds().hi.x, 3.0f, 1e-5f);
    EXPECT_NEAR(scene->shapes[2]->surfaceArea(), 36.0f, 1e-3f);
    EXPECT_NEAR(scene->shapes[3]->surfaceArea(), 24.0f, 1e-3f);
    EXPECT_FALSE(warned("unused")) << allWarnings();
}

TEST_F(LoaderTest, ReadsMitsuba3SceneSettingsAndObjects) {
    write("tri.obj", kTriangleObj);
    const auto scene = load(kScene3);
    EXPECT_EQ(scene->integrator.type, "volpath");
    EXPECT_EQ(scene->integrator.maxDepth, 6);
    EXPECT_EQ(scene->integrator.rrDepth, 2);
    EXPECT_EQ(scene->cameraDesc.fovAxis, FovAxis::Y);
    EXPECT_FLOAT_EQ(scene->cameraDesc.fovDegrees, 45.0f);
    EXPECT_EQ(scene->sampler.sampleCount, 8);
    EXPECT_EQ(scene->film.width, 40);
    EXPECT_EQ(scene->film.cropX, 1);
    EXPECT_EQ(scene->film.cropY, 2);
    EXPECT_EQ(scene->film.regionWidth(), 10);
    EXPECT_EQ(scene->film.regionHeight(), 20);
    ASSERT_EQ(scene->shapes.size(), 2u);
    EXPECT_NEAR(scene->shapes[1]->bounds().center().z, 3.0f, 1e-4f);
    // The area light and the constant environment.
    EXPECT_EQ(scene->emitters.size(), 2u);
    EXPECT_FALSE(warned("unused")) << allWarnings();
}

TEST_F(LoaderTest, MissingIntegratorIsDefaulted) {
    write("tri.obj", kTriangleObj);
    const auto scene = load(R"(<scene version="3.0.0">
        <shape type="obj"><string name="filename" value="tri.obj"/></shape></scene>)");
    EXPECT_TRUE(scene->integrator.typeWasDefaulted);
    EXPECT_EQ(scene->integrator.type, "path");
    ASSERT_EQ(scene->shapes.size(), 1u);
    EXPECT_NE(scene->shapes[0]->bsdf, nullptr);  // the default diffuse BSDF
}

TEST_F(LoaderTest, FocalLengthGivesDiagonalFieldOfView) {
    const auto scene = load(R"(<scene version="0.5.0"><sensor type="perspective">
        <string name="focalLength" value="50mm"/></sensor>
        <shape type="cube"/></scene>)");
    EXPECT_EQ(scene->cameraDesc.fovAxis, FovAxis::Diagonal);
    // 2 atan(43.27 / 100) for the 36 x 24 mm film diagonal.
    EXPECT_NEAR(scene->cameraDesc.fovDegrees, 46.793f, 1e-2f);
}

TEST_F(LoaderTest, DefaultsDefinesAndSubstitution) {
    const char* xml = R"(<scene version="3.0.0">
        <default name="spp" value="64"/>
        <default name="res" value="48"/>
        <default name="integrator" value="path"/>
        <integrator type="$integrator"><integer name="max_depth" value="$spp"/></integrator>
        <sensor type="perspective">
          <film type="hdrfilm">
            <integer name="width" value="$res"/><integer name="height" value="1$res"/>
          </film>
          <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        </sensor>
        <shape type="cube"/></scene>)";
    {
        const auto scene = load(xml);
        EXPECT_EQ(scene->integrator.type, "path");
        EXPECT_EQ(scene->sampler.sampleCount, 64);
        EXPECT_EQ(scene->integrator.maxDepth, 64);
        EXPECT_EQ(scene->film.width, 48);
        EXPECT_EQ(scene->film.height, 148);
    }
    LoadOptions options;
    options.defines["spp"] = "5";
    options.defines["integrator"] = "volpathmis";
    const auto scene = load(xml, options);
    EXPECT_EQ(scene->sampler.sampleCount, 5);
    EXPECT_EQ(scene->integrator.type, "volpathmis");
    EXPECT_EQ(scene->film.width, 48);
}

TEST_F(LoaderTest, IncludesResolveAgainstTheIncludingFileAndTheSceneFolder) {
    write("meshes/tri.obj", kTriangleObj);
    // Mitsuba 3 resolves "include/b.xml" inside include/a.xml against the scene folder.
    write("include/a.xml", R"(<scene version="3.0.0">
        <include filename="include/b.xml"/>
        <default name="res" value="20"/>
        <shape type="obj"><string name="filename" value="meshes/tri.obj"/></shape>
      </scene>)");
    write("include/b.xml", R"(<scene version="3.0.0">
        <bsdf type="diffuse" id="included"/></scene>)");
    const auto scene = load(R"(<scene version="3.0.0">
        <default name="res" value="10"/>
        <include filename="include/a.xml"/>
        <sensor type="perspective"><film type="hdrfilm">
          <integer name="width" value="$res"/></film></sensor>
        <shape type="cube"><ref id="included"/></shape>
      </scene>)");
    ASSERT_EQ(scene->shapes.size(), 2u);
    EXPECT_EQ(scene->film.width, 10);  // the first default wins
}

TEST_F(LoaderTest, RecursiveIncludeIsAnError) {
    write("loop.xml", R"(<scene version="3.0.0"><include filename="scene.xml"/></scene>)");
    const std::string error =
        loadError(R"(<scene version="3.0.0"><include filename="loop.xml"/></scene>)");
    EXPECT_NE(error.find("recursive include"), std::string::npos) << error;
    EXPECT_NE(error.find("loop.xml:1:"), std::string::npos) << error;
}

TEST_F(LoaderTest, PathElementAddsSearchFolder) {
    write("common/meshes/tri.obj", kTriangleObj);
    std::filesystem::create_directories(dir_ / "scenes");
    const std::string scenePath = write("scenes/s.xml", R"(<scene version="3.0.0">
        <path value="../common"/>
        <shape type="obj"><string name="filename" value="meshes/tri.obj"/></shape></scene>)");
    const auto scene = loadScene(scenePath);
    EXPECT_EQ(scene->shapes.size(), 1u);
}

TEST_F(LoaderTest, TransformsComposeInMitsubaOrder) {
    // translate, then rotate 90 degrees about z, then scale x by 2: the point (1, 0, 0)
    // becomes (2, 0, 0) -> (0, 2, 0) -> (0, 2, 0); composing the other way round would give
    // something else for every other order.
    const auto scene = load(R"(<scene version="0.5.0"><sensor type="perspective">
        <transform name="toWorld">
          <translate x="1"/>
          <rotate z="1" angle="90"/>
          <scale x="2"/>
        </transform></sensor><shape type="cube"/></scene>)");
    const Transform& t = scene->cameraDesc.toWorld;
    const Vec3 p = t.applyPoint(Vec3(1, 0, 0));
    EXPECT_NEAR(p.x, 0.0f, 1e-5f);
    EXPECT_NEAR(p.y, 2.0f, 1e-5f);
    EXPECT_NEAR(p.z, 0.0f, 1e-5f);
    const Vec3 q = t.applyPoint(Vec3(0, 1, 0));  // (1,1,0) -> (-1,1,0) -> (-2,1,0)
    EXPECT_NEAR(q.x, -2.0f, 1e-5f);
    EXPECT_NEAR(q.y, 1.0f, 1e-5f);
}

TEST_F(LoaderTest, MatrixIsRowMajorAndValueFormsWork) {
    const auto scene = load(R"(<scene version="3.0.0"><sensor type="perspective">
        <transform name="to_world">
          <matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>
          <scale value="2"/>
          <translate value="1, 1, 1"/>
          <rotate value="0, 0, 1" angle="180"/>
        </transform></sensor><shape type="cube"/></scene>)");
    // (0,0,0) -> (5,6,7) -> (10,12,14) -> (11,13,15) -> (-11,-13,15)
    const Vec3 p = scene->cameraDesc.toWorld.applyPoint(Vec3(0.0f));
    EXPECT_NEAR(p.x, -11.0f, 1e-4f);
    EXPECT_NEAR(p.y, -13.0f, 1e-4f);
    EXPECT_NEAR(p.z, 15.0f, 1e-4f);
}

TEST_F(LoaderTest, IntegratorWrapperIsUnwrappedWithAWarning) {
    const auto scene = load(R"(<scene version="3.0.0">
        <integrator type="moment"><integrator type="volpath">
          <integer name="max_depth" value="16"/></integrator></integrator>
        <shape type="cube"/></scene>)");
    EXPECT_EQ(scene->integrator.type, "volpath");
    EXPECT_EQ(scene->integrator.maxDepth, 16);
    EXPECT_TRUE(warned("moment")) << allWarnings();
}

TEST_F(LoaderTest, UnsupportedFilterAndSamplerWarn) {
    const auto scene = load(R"(<scene version="0.5.0"><sensor type="thinlens">
        <float name="apertureRadius" value="0.1"/>
        <sampler type="ldsampler"><integer name="sampleCount" value="4"/></sampler>
        <film type="hdrfilm"><rfilter type="hamming"/></film></sensor>
        <shape type="cube"/></scene>)");
    EXPECT_EQ(scene->film.filter.type, "gaussian");
    EXPECT_TRUE(warned("hamming")) << allWarnings();
    EXPECT_TRUE(warned("ldsampler")) << allWarnings();
    EXPECT_TRUE(warned("pinhole")) << allWarnings();
}

TEST_F(LoaderTest, ReconstructionFiltersAndTheirParameters) {
    auto filterOf = [&](const std::string& rfilter) {
        return load(R"(<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">)" +
                    rfilter + R"(</film></sensor><shape type="cube"/></scene>)")
            ->film.filter;
    };
    EXPECT_EQ(filterOf("").type, "gaussian");  // Mitsuba's default
    const FilterSettings g =
        filterOf(R"(<rfilter type="gaussian"><float name="stddev" value="0.3"/></rfilter>)");
    EXPECT_EQ(g.type, "gaussian");
    EXPECT_FLOAT_EQ(g.stddev, 0.3f);
    EXPECT_FLOAT_EQ(
        filterOf(R"(<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>)").radius,
        1.5f);
    const FilterSettings m = filterOf(
        R"(<rfilter type="mitchell"><float name="B" value="0.2"/><float name="C" value="0.4"/></rfilter>)");
    EXPECT_FLOAT_EQ(m.b, 0.2f);
    EXPECT_FLOAT_EQ(m.c, 0.4f);
    EXPECT_EQ(
        filterOf(R"(<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>)").lobes,
        2);
    EXPECT_EQ(filterOf(R"(<rfilter type="catmullrom"/>)").type, "catmullrom");
    EXPECT_FALSE(warned("rfilter")) << allWarnings();
    const std::string e =
        loadError(R"(<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">
        <rfilter type="gaussian"><float name="stddev" value="-1"/></rfilter></film></sensor></scene>)");
    EXPECT_NE(e.find("stddev"), std::string::npos) << e;
    EXPECT_NE(e.find("scene.xml:2"), std::string::npos) << e;
}

TEST_F(LoaderTest, UnusedParameterWarningNamesFileLineElementAndParameter) {
    const std::string file = write("scene.xml", R"(<scene version="3.0.0">
  <shape type="cube">
    <float name="wobble" value="1"/>
  </shape>
</scene>)");
    loadScene(file);
    EXPECT_TRUE(warned(file + ":3:")) << allWarnings();
    EXPECT_TRUE(warned("<shape type=\"cube\">")) << allWarnings();
    EXPECT_TRUE(warned("'wobble'")) << allWarnings();
}

TEST_F(LoaderTest, LoadsFromStringWithBaseDir) {
    write("tri.obj", kTriangleObj);
    const auto scene = loadSceneFromString(
        R"(<scene version="3.0.0"><shape type="obj">
             <string name="filename" value="tri.obj"/></shape></scene>)",
        dir_.string(), {}, "inline.xml");
    EXPECT_EQ(scene->shapes.size(), 1u);
}

}  // namespace ears::test

namespace ears::test {

TEST_F(LoaderTest, MediaNestedReferencedAndBoundToShapesAndSensor) {
    const auto scene = load(R"(<scene version="0.5.0">
      <medium type="homogeneous" id="fog">
        <rgb name="sigmaA" value="0.1"/><rgb name="sigmaS" value="0.2"/>
        <phase type="hg"><float name="g" value="0.3"/></phase>
      </medium>
      <sensor type="perspective"><ref id="fog"/></sensor>
      <shape type="sphere">
        <medium type="homogeneous" name="interior">
          <rgb name="sigmaA" value="1"/><rgb name="sigmaS" value="1"/>
        </medium>
        <ref name="exterior" id="fog"/>
      </shape>
      <shape type="cube"><ref id="fog" name="interior"/>
        <bsdf type="dielectric"/></shape>
    </scene>)");
    ASSERT_EQ(scene->media.size(), 2u);
    EXPECT_EQ(scene->cameraMedium, scene->media[0].get());
    const Shape& sphere = *scene->shapes[0];
    EXPECT_EQ(sphere.exterior, scene->media[0].get());
    EXPECT_EQ(sphere.interior, scene->media[1].get());
    // A Mitsuba 0.5 medium boundary without a BSDF is index-matched.
    EXPECT_TRUE(sphere.bsdf->isNull());
    EXPECT_EQ(scene->shapes[1]->interior, scene->media[0].get());
    EXPECT_FALSE(scene->shapes[1]->bsdf->isNull());
    EXPECT_FALSE(warned("unused")) << allWarnings();
}

TEST_F(LoaderTest, DefaultBsdfsFollowTheDialect) {
    // Mitsuba 0.5: an emitter without a BSDF is black; Mitsuba 3: diffuse as always.
    const char* shapes = R"(<shape type="sphere"><emitter type="area">
        <rgb name="radiance" value="1"/></emitter></shape><shape type="cube"/></scene>)";
    const auto old = load(std::string(R"(<scene version="0.5.0">)") + shapes);
    EXPECT_TRUE(old->shapes[0]->bsdf->albedo(BsdfQuery{}).isBlack());
    EXPECT_FALSE(old->shapes[1]->bsdf->albedo(BsdfQuery{}).isBlack());
    const auto v3 = load(std::string(R"(<scene version="3.0.0">)") + shapes);
    EXPECT_FALSE(v3->shapes[0]->bsdf->albedo(BsdfQuery{}).isBlack());
}

TEST_F(LoaderTest, NestedBsdfsAndTexturesReachTheirParents) {
    const auto scene = load(R"(<scene version="3.0.0">
      <texture type="checkerboard" id="tex"/>
      <bsdf type="twosided" id="two">
        <bsdf type="diffuse"><ref name="reflectance" id="tex"/></bsdf>
      </bsdf>
      <shape type="rectangle"><ref id="two"/></shape>
      <shape type="rectangle"><bsdf type="blendbsdf">
        <float name="weight" value="0.5"/>
        <bsdf type="diffuse"/><bsdf type="conductor"/></bsdf></shape>
    </scene>)");
    ASSERT_EQ(scene->shapes.size(), 2u);
    // The checkerboard defaults (0.4 / 0.2) average to 0.3.
    EXPECT_NEAR(scene->shapes[0]->bsdf->albedo(BsdfQuery{Vec2(0.25f, 0.25f)}).r, 0.4f, 1e-6f);
    EXPECT_NEAR(scene->shapes[0]->bsdf->albedo(BsdfQuery{Vec2(0.75f, 0.25f)}).r, 0.2f, 1e-6f);
    EXPECT_FALSE(warned("unused")) << allWarnings();
}

}  // namespace ears::test

namespace ears::test {

TEST_F(LoaderTest, Mitsuba3MediaWithNestedVolumesAndPhase) {
    const auto scene = load(R"(<scene version="3.0.0">
      <medium type="heterogeneous" id="smoke">
        <volume name="sigma_t" type="constvolume"><rgb name="value" value="2"/></volume>
        <rgb name="albedo" value="0.5, 0.6, 0.7"/>
        <float name="scale" value="3"/>
        <phase type="isotropic"/>
      </medium>
      <shape type="cube">
        <bsdf type="null"/>
        <ref id="smoke" name="interior"/>
      </shape>
      <shape type="sphere">
        <medium type="homogeneous" name="exterior">
          <rgb name="sigma_t" value="1"/><rgb name="albedo" value="0.9"/>
          <phase type="hg"><float name="g" value="0.7"/></phase>
        </medium>
      </shape>
    </scene>)");
    ASSERT_EQ(scene->media.size(), 2u);
    EXPECT_EQ(scene->shapes[0]->interior, scene->media[0].get());
    EXPECT_TRUE(scene->shapes[0]->bsdf->isNull());
    EXPECT_EQ(scene->shapes[1]->exterior, scene->media[1].get());
    EXPECT_EQ(scene->shapes[1]->interior, nullptr);
    EXPECT_FALSE(warned("unused")) << allWarnings();
}

}  // namespace ears::test

namespace ears::test {

// Deep nesting is bounded with a message (5,000 nested masks overflowed the stack), and
// nested twosided BSDFs load in linear time (depth 30 took 9.5 s, 35 never ended; issue 12).
TEST_F(LoaderTest, DeepNestingIsAnErrorAndNestedTwoSidedLoadsFast) {
    auto nested = [](const std::string& open, const std::string& close, int depth) {
        std::string s;
        for (int i = 0; i < depth; ++i) s += open;
        s += R"(<bsdf type="diffuse"/>)";
        for (int i = 0; i < depth; ++i) s += close;
        return s;
    };
    const std::string masks =
        nested(R"(<bsdf type="mask"><float name="opacity" value="0.5"/>)", "</bsdf>", 5000);
    const std::string e =
        loadError(R"(<scene version="3.0.0"><sensor type="perspective"/><shape type="sphere">)" +
                  masks + "</shape></scene>");
    EXPECT_NE(e.find("nested more than 64 levels"), std::string::npos) << e.substr(0, 300);
    EXPECT_NE(e.find("scene.xml:1"), std::string::npos) << e.substr(0, 300);

    const auto scene =
        load(R"(<scene version="3.0.0"><sensor type="perspective"/><shape type="sphere">)" +
             nested(R"(<bsdf type="twosided">)", "</bsdf>", 60) + "</shape></scene>");
    ASSERT_EQ(scene->shapes.size(), 1u);
    EXPECT_EQ(scene->shapes[0]->bsdf->lobes() & kLobeTransmission, 0u);
}

}  // namespace ears::test
