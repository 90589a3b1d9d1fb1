// The media factories behind <medium>, <phase> and <volume>: both Mitsuba dialects, the
// .vol placement rules, and clear errors. Lives in the scene room because the factories
// need the loader's Properties (the media algorithms are tested in tests/media/).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "loader_fixture.h"
#include "media/heterogeneous_medium.h"
#include "media/homogeneous_medium.h"
#include "media/medium.h"
#include "media/phase_function.h"
#include "media/rayleigh_phase.h"
#include "media/tabulated_phase.h"
#include "media/vol_grid.h"
#include "scene/scene.h"

namespace ears {
namespace {

class MediaFactoryTest : public test::LoaderTest {
protected:
    // A scene with a cube whose interior is medium "m", plus `body` at top level.
    std::string scene(const std::string& version, const std::string& body) const {
        return "<scene version=\"" + version + "\"><sensor type=\"perspective\"/>" + body +
               "<shape type=\"cube\"><ref name=\"interior\" id=\"m\"/></shape></scene>";
    }
    void SetUp() override {
        LoaderTest::SetUp();
        // 3 x 2 x 2 grid, value = x index + 1, box [0, 2] x [0, 1] x [0, 1].
        std::vector<float> data;
        for (int z = 0; z < 2; ++z)
            for (int y = 0; y < 2; ++y)
                for (int x = 0; x < 3; ++x) data.push_back(float(x + 1));
        Bounds3 box;
        box.lo = Vec3(0.0f);
        box.hi = Vec3(2, 1, 1);
        writeVolFile(path("ramp.vol"), DenseGrid(3, 2, 2, 1, std::move(data)), box);
    }
    const Medium& onlyMedium(const Scene& s) {
        EXPECT_EQ(s.media.size(), 1u);
        return *s.media.at(0);
    }
};

TEST_F(MediaFactoryTest, HomogeneousMitsuba05Names) {
    const auto s = load(scene("0.5.0", R"(<medium type="homogeneous" id="m">
        <rgb name="sigmaA" value="0.4 0.3 0.01"/><rgb name="sigmaS" value="1 1 1"/>
        <float name="scale" value="0.25"/>
        <phase type="hg"><float name="g" value="0.5"/></phase></medium>)"));
    const Medium& m = onlyMedium(*s);
    EXPECT_TRUE(m.isHomogeneous());
    EXPECT_FALSE(m.isEmissive());
    EXPECT_NEAR(m.at(Vec3(0.0f)).sigmaA.r, 0.1f, 1e-6f);
    EXPECT_NEAR(m.at(Vec3(0.0f)).sigmaS.b, 0.25f, 1e-6f);
    EXPECT_FLOAT_EQ(m.phase().meanCosine(), 0.5f);
    EXPECT_EQ(s->shapes.at(0)->interior, &m);
}

TEST_F(MediaFactoryTest, HomogeneousMitsuba3Names) {
    const auto s = load(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <float name="scale" value="10"/><rgb name="sigma_t" value="1, 0.2, 1"/>
        <rgb name="albedo" value="0.5, 0.5, 0.99"/><phase type="isotropic"/></medium>)"));
    const MediumSample ms = onlyMedium(*s).at(Vec3(0.0f));
    EXPECT_NEAR(ms.sigmaT().g, 2.0f, 1e-5f);
    EXPECT_NEAR(ms.sigmaS.b, 9.9f, 1e-4f);
    EXPECT_EQ(onlyMedium(*s).phase().name(), "isotropic");
    EXPECT_TRUE(allWarnings().empty()) << allWarnings();
}

TEST_F(MediaFactoryTest, HeterogeneousMitsuba05GridVolume) {
    const auto s = load(scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <string name="method" value="woodcock"/>
        <volume name="density" type="gridvolume"><string name="filename" value="ramp.vol"/></volume>
        <volume name="albedo" type="constvolume"><rgb name="value" value="0.9"/></volume>
        <float name="scale" value="100"/><float name="stepSize" value="0.1"/>
        <phase type="hg"><float name="g" value="0.0"/></phase></medium>)"));
    const Medium& m = onlyMedium(*s);
    EXPECT_FALSE(m.isHomogeneous());
    // Node-centred over the file's box: x = 1 is the middle voxel (value 2).
    EXPECT_NEAR(m.at(Vec3(1.0f, 0.5f, 0.5f)).sigmaT().r, 200.0f, 1e-3f);
    EXPECT_NEAR(m.at(Vec3(0.0f, 0.0f, 0.0f)).sigmaT().r, 100.0f, 1e-3f);
    EXPECT_NEAR(m.at(Vec3(1.0f, 0.5f, 0.5f)).sigmaS.g, 180.0f, 1e-2f);
    EXPECT_EQ(m.at(Vec3(2.5f, 0.5f, 0.5f)).sigmaT(), Rgb(0.0f));
    EXPECT_NEAR(m.bounds().hi.x, 2.0f, 1e-5f);
    EXPECT_TRUE(allWarnings().empty()) << allWarnings();
}

TEST_F(MediaFactoryTest, GridVolumeMinMaxOverrideTheFileBox) {
    const auto s = load(scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="gridvolume"><string name="filename" value="ramp.vol"/>
            <point name="min" x="10" y="0" z="0"/><point name="max" x="14" y="1" z="1"/>
        </volume><float name="densityMultiplier" value="2"/></medium>)"));
    const Medium& m = onlyMedium(*s);
    EXPECT_NEAR(m.at(Vec3(12.0f, 0.5f, 0.5f)).sigmaT().r, 4.0f, 1e-4f);
    EXPECT_NEAR(m.bounds().lo.x, 10.0f, 1e-5f);
    EXPECT_NEAR(m.bounds().hi.x, 14.0f, 1e-5f);
}

TEST_F(MediaFactoryTest, HeterogeneousMitsuba3SigmaT) {
    const auto s = load(scene("3.0.0", R"(<medium type="heterogeneous" id="m">
        <float name="scale" value="5"/>
        <volume name="sigma_t" type="gridvolume">
            <transform name="to_world"><scale x="3" y="3" z="3"/></transform>
            <boolean name="use_grid_bbox" value="false"/>
            <string name="filename" value="ramp.vol"/></volume>
        <rgb name="albedo" value="0.99, 0.5, 0.5"/><phase type="isotropic"/></medium>)"));
    const Medium& m = onlyMedium(*s);
    // Unit cube scaled by 3, cell-centred: voxel x = 1 sits at world x = 1.5.
    EXPECT_NEAR(m.at(Vec3(1.5f, 1.0f, 1.0f)).sigmaT().r, 10.0f, 1e-4f);
    EXPECT_NEAR(m.at(Vec3(0.1f, 1.0f, 1.0f)).sigmaT().r, 5.0f, 1e-4f);  // clamped edge
    EXPECT_NEAR(m.at(Vec3(1.5f, 1.0f, 1.0f)).sigmaS.g, 5.0f, 1e-4f);
    EXPECT_NEAR(m.bounds().hi.y, 3.0f, 1e-5f);
}

TEST_F(MediaFactoryTest, ErrorsNameTheFile) {
    std::string e = loadError(scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="gridvolume"><string name="filename" value="nope.vol"/>
        </volume></medium>)"));
    EXPECT_NE(e.find("nope.vol"), std::string::npos) << e;
    write("bad.vol", "VOL\x03garbage");
    e = loadError(scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="gridvolume"><string name="filename" value="bad.vol"/>
        </volume></medium>)"));
    EXPECT_NE(e.find("bad.vol"), std::string::npos) << e;
    EXPECT_NE(e.find("scene.xml"), std::string::npos) << e;
    e = loadError(scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="gridvolume"><string name="filename" value="cloud.vdb"/>
        </volume></medium>)"));
    EXPECT_NE(e.find("cloud.vdb"), std::string::npos) << e;
    e = loadError(scene("0.5.0", R"(<medium type="fog" id="m"/>)"));
    EXPECT_NE(e.find("homogeneous"), std::string::npos) << e;
    e = loadError(scene("0.5.0", R"(<medium type="homogeneous" id="m">
        <phase type="hg"><float name="g" value="1"/></phase></medium>)"));
    EXPECT_NE(e.find("g"), std::string::npos) << e;
    e = loadError(scene("0.5.0", R"(<medium type="homogeneous" id="m">
        <rgb name="sigmaA" value="1"/><rgb name="sigma_t" value="1"/></medium>)"));
    EXPECT_NE(e.find("not both"), std::string::npos) << e;
    e = loadError(scene("0.5.0", R"(<medium type="homogeneous" id="m">
        <rgb name="sigmaS" value="-1"/></medium>)"));
    EXPECT_NE(e.find("parameter 'sigmaS'"), std::string::npos) << e;  // as the scene spelt it
}

TEST_F(MediaFactoryTest, Mitsuba3PhaseFunctionsRayleighTabulatedAndBlended) {
    const auto s = load(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="blendphase"><float name="weight" value="0.25"/>
          <phase name="phase_1" type="tabphase"><string name="values" value="0.5, 1 2,4"/></phase>
          <phase name="phase_0" type="rayleigh"/>
        </phase></medium>)"));
    const PhaseFunction& p = onlyMedium(*s).phase();
    EXPECT_EQ(p.name(), "blendphase");
    // phase_0 (Rayleigh, mean cosine 0) has weight 0.75, phase_1 (the table) 0.25.
    const TabulatedPhase table({0.5, 1, 2, 4});
    EXPECT_NEAR(p.meanCosine(), 0.25f * table.meanCosine(), 1e-6f);
    const Vec3 wo(0, 0, 1);
    EXPECT_NEAR(p.eval(wo, -wo),
                0.75f * RayleighPhase().eval(wo, -wo) + 0.25f * table.eval(wo, -wo), 1e-6f);
    EXPECT_FALSE(warned("unused")) << allWarnings();

    std::string e = loadError(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="tabphase"><string name="values" value="1, x, 2"/></phase></medium>)"));
    EXPECT_NE(e.find("values"), std::string::npos) << e;
    EXPECT_NE(e.find("'x'"), std::string::npos) << e;
    e = loadError(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="tabphase"><string name="values" value="0, 0"/></phase></medium>)"));
    EXPECT_NE(e.find("zero"), std::string::npos) << e;
    e = loadError(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="blendphase"><phase type="rayleigh"/></phase></medium>)"));
    EXPECT_NE(e.find("exactly two"), std::string::npos) << e;
    e = loadError(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="blendphase"><float name="weight" value="2"/>
        <phase type="rayleigh"/><phase type="isotropic"/></phase></medium>)"));
    EXPECT_NE(e.find("weight"), std::string::npos) << e;
    e = loadError(scene("3.0.0", R"(<medium type="homogeneous" id="m">
        <phase type="sggx"/></medium>)"));
    EXPECT_NE(e.find("not supported"), std::string::npos) << e;
}

TEST_F(MediaFactoryTest, AMediumSlotReferencingABsdfIsAnError) {
    const std::string e = loadError(R"(<scene version="3.0.0"><sensor type="perspective"/>
        <bsdf type="diffuse" id="paint"/>
        <shape type="sphere"><ref id="paint" name="interior"/></shape></scene>)");
    EXPECT_NE(e.find("'interior' must be a <medium>"), std::string::npos) << e;
    EXPECT_NE(e.find("'paint' is a <bsdf>"), std::string::npos) << e;
    EXPECT_NE(e.find("scene.xml:3"), std::string::npos) << e;
}

TEST_F(MediaFactoryTest, GridFilterTypeNearestAndWrapModes) {
    // ramp.vol (0.5 dialect: node-centred over [0, 2]) holds x index + 1 along x.
    auto grid = [&](const std::string& extra) {
        return scene("0.5.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="gridvolume"><string name="filename" value="ramp.vol"/>)" +
                                  extra + "</volume></medium>");
    };
    auto s = load(grid(""));
    EXPECT_NEAR(onlyMedium(*s).at(Vec3(0.4f, 0.5f, 0.5f)).sigmaT().r, 1.4f, 1e-5f);
    s = load(grid(R"(<string name="filter_type" value="nearest"/>)"));
    EXPECT_NEAR(onlyMedium(*s).at(Vec3(0.4f, 0.5f, 0.5f)).sigmaT().r, 1.0f, 1e-6f);
    EXPECT_NEAR(onlyMedium(*s).at(Vec3(0.6f, 0.5f, 0.5f)).sigmaT().r, 2.0f, 1e-6f);
    EXPECT_NEAR(onlyMedium(*s).at(Vec3(1.9f, 0.5f, 0.5f)).sigmaT().r, 3.0f, 1e-6f);
    EXPECT_FALSE(warned("unused")) << allWarnings();
    std::string e = loadError(grid(R"(<string name="filter_type" value="cubic"/>)"));
    EXPECT_NE(e.find("filter_type"), std::string::npos) << e;
    e = loadError(grid(R"(<string name="wrap_mode" value="repeat"/>)"));
    EXPECT_NE(e.find("wrap_mode"), std::string::npos) << e;
    EXPECT_NE(e.find("clamp"), std::string::npos) << e;
}

TEST_F(MediaFactoryTest, Mitsuba3HeterogeneousMediumIsConfinedToTheBoxOfItsSigmaT) {
    // A constvolume's to_world places the box [-1, 3] x [0, 1] x [0, 2]; outside it the
    // medium is empty even though the shape bound to it extends further.
    auto s = load(scene("3.0.0", R"(<medium type="heterogeneous" id="m">
        <volume name="sigma_t" type="constvolume"><float name="value" value="2"/>
          <transform name="to_world"><scale x="4" y="1" z="2"/><translate x="-1"/></transform>
        </volume><float name="albedo" value="0.5"/></medium>)"));
    const Medium& boxed = onlyMedium(*s);
    EXPECT_FLOAT_EQ(boxed.at(Vec3(2.5f, 0.5f, 1.5f)).sigmaT().r, 2.0f);
    EXPECT_FLOAT_EQ(boxed.at(Vec3(-0.9f, 0.1f, 0.1f)).sigmaT().g, 2.0f);
    EXPECT_FLOAT_EQ(boxed.at(Vec3(3.5f, 0.5f, 1.0f)).sigmaT().r, 0.0f);
    EXPECT_FLOAT_EQ(boxed.at(Vec3(0.0f, 1.5f, 1.0f)).sigmaT().r, 0.0f);
    EXPECT_NEAR(boxed.bounds().lo.x, -1.0f, 1e-5f);
    EXPECT_NEAR(boxed.bounds().hi.z, 2.0f, 1e-5f);
    EXPECT_FALSE(warned("unused")) << allWarnings();

    // A plain float sigma_t is a constvolume without to_world: the unit cube, with a note.
    s = load(scene("3.0.0", R"(<medium type="heterogeneous" id="m">
        <float name="sigma_t" value="3"/></medium>)"));
    EXPECT_FLOAT_EQ(onlyMedium(*s).at(Vec3(0.5f)).sigmaT().r, 3.0f);
    EXPECT_FLOAT_EQ(onlyMedium(*s).at(Vec3(1.5f, 0.5f, 0.5f)).sigmaT().r, 0.0f);
    EXPECT_TRUE(infoed("unit cube")) << allWarnings();

    // Mitsuba 0.6's constant `density` has no box: it fills the shape.
    s = load(scene("0.6.0", R"(<medium type="heterogeneous" id="m">
        <volume name="density" type="constvolume"><float name="value" value="1.5"/></volume>
        </medium>)"));
    EXPECT_FLOAT_EQ(onlyMedium(*s).at(Vec3(7.0f, -3.0f, 2.0f)).sigmaT().r, 1.5f);
}

// Every medium of the shared validation scenes builds (the scenes' other parts are the
// loader's business; this checks only that loading succeeds and media exist).
TEST_F(MediaFactoryTest, SharedValidationScenesLoad) {
    namespace fs = std::filesystem;
    const fs::path root(EARS_SHARED_DIR "/scenes");
    const std::vector<fs::path> dirs = {root / "lajolla/volpath_test",
                                        root / "mitsuba3/tests/scenes/participating_media"};
    if (!fs::is_directory(dirs[0]) && !fs::is_directory(dirs[1]))
        GTEST_SKIP() << "shared scenes not found under " << root;
    int loaded = 0;
    for (const fs::path& dir : dirs) {
        if (!fs::is_directory(dir)) continue;
        for (const auto& entry : fs::directory_iterator(dir)) {
            if (entry.path().extension() != ".xml") continue;
            try {
                const auto s = loadScene(entry.path().string());
                EXPECT_FALSE(s->media.empty() &&
                             entry.path().filename() != "test_surf_area_light_volpath.xml")
                    << entry.path();
                ++loaded;
            } catch (const std::exception& e) {
                ADD_FAILURE() << entry.path() << ": " << e.what();
            }
        }
    }
    EXPECT_GT(loaded, 0);
    // No medium, phase or volume parameter of these scenes goes unread.
    for (const std::string& w : warnings_)
        for (const char* tag : {"<medium", "<phase", "<volume"})
            EXPECT_EQ(w.find(tag), std::string::npos) << w;
}

}  // namespace
}  // namespace ears
