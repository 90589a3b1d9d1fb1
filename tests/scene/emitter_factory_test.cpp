// createEmitter: type dispatch, both dialects' parameter names, Mitsuba's defaults and
// errors that name the scene file and line. Properties are filled directly, as the
// loader would after parsing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "scene/emitters/area_emitter.h"
#include "scene/emitters/directional_emitter.h"
#include "scene/emitters/envmap_emitter.h"
#include "scene/emitters/point_emitter.h"
#include "scene/emitters/spot_emitter.h"
#include "scene/factories.h"
#include "scene/interaction.h"
#include "scene/loader/properties_impl.h"

namespace ears {
namespace {

Properties emitterProps(const std::string& type) {
    return Properties("emitter", type, Properties::Location{"scene.xml", 12});
}

void addFloat(Properties& props, const std::string& name, float v) {
    Param p;
    p.name = name;
    p.kind = ParamKind::Float;
    p.tag = "float";
    p.text = std::to_string(v);
    p.number = v;
    p.rgb = Rgb(v);
    p.line = 13;
    props.impl().addParam(p);
}

void addRgb(Properties& props, const std::string& name, Rgb v) {
    Param p;
    p.name = name;
    p.kind = ParamKind::Rgb;
    p.tag = "rgb";
    p.text = "rgb";
    p.rgb = v;
    p.line = 14;
    props.impl().addParam(p);
}

void addVec(Properties& props, const std::string& name, Vec3 v, ParamKind kind) {
    Param p;
    p.name = name;
    p.kind = kind;
    p.tag = kind == ParamKind::Point ? "point" : "vector";
    p.text = "vec";
    p.vec = v;
    p.line = 15;
    props.impl().addParam(p);
}

void addTransform(Properties& props, const std::string& name, const Transform& t) {
    Param p;
    p.name = name;
    p.kind = ParamKind::Transform;
    p.tag = "transform";
    p.transform = t;
    p.line = 16;
    props.impl().addParam(p);
}

void addString(Properties& props, const std::string& name, const std::string& v) {
    Param p;
    p.name = name;
    p.kind = ParamKind::String;
    p.tag = "string";
    p.text = v;
    p.line = 17;
    props.impl().addParam(p);
}

// Runs `f`, expecting an InputError whose message contains every fragment.
template <typename F>
void expectInputError(F f, std::initializer_list<std::string> fragments) {
    try {
        f();
        ADD_FAILURE() << "no InputError thrown";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        for (const std::string& frag : fragments)
            EXPECT_NE(msg.find(frag), std::string::npos) << "'" << frag << "' not in: " << msg;
    }
}

TEST(EmitterFactory, KnownTypesAndUnknownTypeError) {
    const auto& types = knownEmitterTypes();
    for (const char* t : {"area", "point", "spot", "directional", "constant", "envmap"})
        EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;
    expectInputError([] { createEmitter(emitterProps("sunsky")); },
                     {"scene.xml:12", "sunsky", "envmap", "point"});
}

TEST(EmitterFactory, PointFromPositionOrToWorld) {
    Properties a = emitterProps("point");
    addVec(a, "position", Vec3(1, 2, 3), ParamKind::Point);
    addRgb(a, "intensity", Rgb(5.0f));
    const auto pa = std::dynamic_pointer_cast<PointEmitter>(createEmitter(a));
    ASSERT_TRUE(pa);
    EXPECT_EQ(pa->position(), Vec3(1, 2, 3));
    const auto s = pa->sample(Vec3(1, 2, 1), Vec2(0, 0));
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->radiance.r, 5.0f / 4, 1e-6f);

    Properties b = emitterProps("point");
    addTransform(b, "toWorld", Transform::translate(Vec3(-1, 0, 2)));  // 0.5 dialect
    const auto pb = std::dynamic_pointer_cast<PointEmitter>(createEmitter(b));
    ASSERT_TRUE(pb);
    EXPECT_EQ(pb->position(), Vec3(-1, 0, 2));
    EXPECT_NEAR(pb->sample(Vec3(-1, 0, 0), Vec2(0, 0))->radiance.g, 1.0f / 4, 1e-6f);  // I = 1

    Properties c = emitterProps("point");
    addVec(c, "position", Vec3(1, 2, 3), ParamKind::Point);
    addTransform(c, "to_world", Transform());
    expectInputError([&] { createEmitter(c); }, {"scene.xml:15", "position", "not both"});
}

TEST(EmitterFactory, SpotDefaultsAndBothDialects) {
    Properties a = emitterProps("spot");  // Mitsuba's defaults: cutoff 20, beam 15 degrees
    const auto sa = std::dynamic_pointer_cast<SpotEmitter>(createEmitter(a));
    ASSERT_TRUE(sa);
    auto at = [](float deg) { return Vec3(std::sin(degToRad(deg)), 0, std::cos(degToRad(deg))); };
    EXPECT_NEAR(sa->falloff(at(17.5f)), 0.5f, 1e-4f);
    EXPECT_EQ(sa->falloff(at(14.0f)), 1.0f);
    EXPECT_EQ(sa->falloff(at(21.0f)), 0.0f);

    Properties b = emitterProps("spot");
    addFloat(b, "cutoffAngle", 40.0f);  // beam defaults to 3/4 of it: 30
    const auto sb = std::dynamic_pointer_cast<SpotEmitter>(createEmitter(b));
    EXPECT_NEAR(sb->falloff(at(35.0f)), 0.5f, 1e-4f);

    Properties c = emitterProps("spot");
    addFloat(c, "cutoff_angle", 40.0f);
    addFloat(c, "beam_width", 20.0f);
    const auto sc = std::dynamic_pointer_cast<SpotEmitter>(createEmitter(c));
    EXPECT_NEAR(sc->falloff(at(30.0f)), 0.5f, 1e-4f);

    Properties d = emitterProps("spot");
    addFloat(d, "cutoff_angle", 20.0f);
    addFloat(d, "beam_width", 30.0f);
    expectInputError([&] { createEmitter(d); }, {"scene.xml:13", "beam_width"});
}

TEST(EmitterFactory, DirectionalFromDirectionOrToWorld) {
    Properties a = emitterProps("directional");
    addVec(a, "direction", Vec3(0, -2, 0), ParamKind::Vector);
    addRgb(a, "irradiance", Rgb(3.0f));
    const auto da = std::dynamic_pointer_cast<DirectionalEmitter>(createEmitter(a));
    ASSERT_TRUE(da);
    EXPECT_EQ(da->direction(), Vec3(0, -1, 0));
    EXPECT_EQ(da->sample(Vec3(0.0f), Vec2(0, 0))->radiance, Rgb(3.0f));

    Properties b = emitterProps("directional");
    addTransform(b, "to_world", Transform::rotate(Vec3(0, 1, 0), 90.0f));  // +z -> +x
    const auto db = std::dynamic_pointer_cast<DirectionalEmitter>(createEmitter(b));
    EXPECT_NEAR(db->direction().x, 1.0f, 1e-6f);

    Properties c = emitterProps("directional");
    addVec(c, "direction", Vec3(0.0f), ParamKind::Vector);
    expectInputError([&] { createEmitter(c); }, {"direction", "nonzero"});
}

TEST(EmitterFactory, ConstantAndArea) {
    Properties a = emitterProps("constant");
    addRgb(a, "radiance", Rgb(0.25f, 0.5f, 1));
    const EmitterRef c = createEmitter(a);
    EXPECT_TRUE(c->isInfinite());
    EXPECT_EQ(c->radianceEscaped(Vec3(0, 0, 1)), Rgb(0.25f, 0.5f, 1));

    Properties b = emitterProps("area");
    addRgb(b, "radiance", Rgb(7.0f));
    const EmitterRef area = createEmitter(b);
    ASSERT_TRUE(std::dynamic_pointer_cast<AreaEmitter>(area));
    SurfaceInteraction hit;
    hit.ng = Vec3(0, 0, 1);
    EXPECT_EQ(area->radianceSurface(hit, Vec3(0, 0, 1)), Rgb(7.0f));

    Properties d = emitterProps("constant");  // Mitsuba's default radiance is 1
    EXPECT_EQ(createEmitter(d)->radianceEscaped(Vec3(1, 0, 0)), Rgb(1.0f));
}

TEST(EmitterFactory, EnvMapLoadsFileThroughSearchPaths) {
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("ears_envmap_factory_" + std::to_string(::getpid()));
    fs::create_directories(dir / "textures");
    Image img(4, 3);
    for (int x = 0; x < 4; ++x) img.at(x, 1) = Rgb(float(x + 1));
    writeExr((dir / "textures" / "sky.exr").string(), img);

    Properties a = emitterProps("envmap");
    a.impl().searchPaths = {dir.string()};
    addString(a, "filename", "textures/sky.exr");
    addFloat(a, "scale", 2.0f);
    const auto env = std::dynamic_pointer_cast<EnvMapEmitter>(createEmitter(a));
    ASSERT_TRUE(env);
    const float s = std::sqrt(0.5f);
    EXPECT_NEAR(env->radianceEscaped(Vec3(s, 0, s)).r, 4.0f, 1e-4f);  // pixel (1, 1) x 2

    Properties b = emitterProps("envmap");
    b.impl().searchPaths = {dir.string()};
    addString(b, "filename", "textures/missing.exr");
    expectInputError([&] { createEmitter(b); }, {"scene.xml:12", "missing.exr"});

    // A file that exists but is not an image: the error names the file and the element.
    {
        std::FILE* f = std::fopen((dir / "textures" / "bad.exr").string().c_str(), "w");
        ASSERT_TRUE(f);
        std::fputs("not an image", f);
        std::fclose(f);
    }
    Properties c = emitterProps("envmap");
    c.impl().searchPaths = {dir.string()};
    addString(c, "filename", "textures/bad.exr");
    expectInputError([&] { createEmitter(c); }, {"scene.xml:12", "bad.exr"});
    std::error_code ec;
    fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace ears
