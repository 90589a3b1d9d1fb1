// createBsdf: type dispatch, both dialects' parameter names, Mitsuba's defaults and errors
// that name the scene file, the line and what was expected. Properties are filled
// directly, as the loader would after parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "core/error.h"
#include "scene/bsdfs/fresnel.h"
#include "scene/factories.h"
#include "scene/loader/properties_impl.h"

namespace ears {
namespace {

Properties bsdfProps(const std::string& type, int sceneVersion = 3) {
    Properties props("bsdf", type, Properties::Location{"scene.xml", 20});
    props.impl().sceneMajorVersion = sceneVersion;
    return props;
}

void addFloat(Properties& props, const std::string& name, float v, int line = 21) {
    Param p;
    p.name = name;
    p.kind = ParamKind::Float;
    p.tag = "float";
    p.text = std::to_string(v);
    p.number = v;
    p.rgb = Rgb(v);
    p.line = line;
    props.impl().addParam(p);
}

void addString(Properties& props, const std::string& name, const std::string& v, int line = 22) {
    Param p;
    p.name = name;
    p.kind = ParamKind::String;
    p.tag = "string";
    p.text = v;
    p.line = line;
    props.impl().addParam(p);
}

void addRgb(Properties& props, const std::string& name, Rgb v) {
    Param p;
    p.name = name;
    p.kind = ParamKind::Rgb;
    p.tag = "rgb";
    p.text = "rgb";
    p.rgb = v;
    p.line = 23;
    props.impl().addParam(p);
}

void addChild(Properties& props, BsdfRef bsdf) {
    Child c;
    c.tag = "bsdf";
    c.line = 24;
    c.bsdf = std::move(bsdf);
    props.impl().children.push_back(c);
}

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

// Weight of the refracted sample at normal incidence: 1 / eta^2 in radiance transport.
float refractionEta(const Bsdf& bsdf) {
    const auto s = bsdf.sample({}, Vec3(0, 0, 1), 0.999f, {0.5f, 0.5f});
    return s ? s->eta : 0.0f;
}

TEST(BsdfFactory, KnownTypesAndUnknownTypeError) {
    const auto& types = knownBsdfTypes();
    for (const char* t : {"diffuse", "dielectric", "thindielectric", "roughdielectric", "conductor",
                          "roughconductor", "plastic", "roughplastic", "null", "twosided"}) {
        EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;
    }
    expectInputError([] { createBsdf(bsdfProps("hair")); },
                     {"scene.xml:20", "hair", "roughplastic", "diffuse"});
}

TEST(BsdfFactory, DiffuseDefaultAndReflectance) {
    const auto grey = createBsdf(bsdfProps("diffuse"));
    EXPECT_NEAR(grey->albedo({}).g, 0.5f, 1e-6f);
    Properties p = bsdfProps("diffuse");
    addRgb(p, "reflectance", Rgb(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(createBsdf(p)->albedo({}), Rgb(0.1f, 0.2f, 0.3f));
}

TEST(BsdfFactory, DielectricIorsByNumberOrNameInBothDialects) {
    EXPECT_NEAR(refractionEta(*createBsdf(bsdfProps("dielectric"))), 1.5046f / 1.000277f, 1e-5f);

    Properties named = bsdfProps("dielectric");
    addString(named, "int_ior", "water");
    addString(named, "ext_ior", "vacuum");
    EXPECT_NEAR(refractionEta(*createBsdf(named)), 1.333f, 1e-5f);

    Properties old = bsdfProps("thindielectric", 0);
    addFloat(old, "intIOR", 1.7f);
    addFloat(old, "extIOR", 1.0f);
    const auto thin = createBsdf(old);
    const auto s = thin->sample({}, Vec3(0, 0, 1), 0.0f, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    const float r = fresnelDielectric(1.0f, 1.7f).reflectance;
    EXPECT_NEAR(s->pdf, 2 * r / (1 + r), 1e-5f);

    Properties bad = bsdfProps("dielectric");
    addString(bad, "int_ior", "unobtainium", 31);
    expectInputError([&] { createBsdf(bad); },
                     {"scene.xml:31", "int_ior", "unobtainium", "bk7", "water"});
    Properties negative = bsdfProps("dielectric");
    addFloat(negative, "intIOR", -1.0f, 32);
    expectInputError([&] { createBsdf(negative); }, {"scene.xml:32", "intIOR", "positive"});
}

TEST(BsdfFactory, RoughDielectricDistributionAndAlphas) {
    Properties p = bsdfProps("roughdielectric");
    addString(p, "distribution", "ggx");
    addFloat(p, "alpha_u", 0.1f);
    addFloat(p, "alpha_v", 0.4f);
    const auto bsdf = createBsdf(p);
    EXPECT_EQ(bsdf->lobes(), kLobeGlossy | kLobeReflection | kLobeTransmission);
    // Anisotropy: the lobe is wider along v than along u.
    const Vec3 wo(0, 0, 1);
    const Vec3 alongU = normalize(Vec3(0.3f, 0, 1)), alongV = normalize(Vec3(0, 0.3f, 1));
    EXPECT_GT(bsdf->eval({}, wo, alongV).r, bsdf->eval({}, wo, alongU).r);

    Properties both = bsdfProps("roughdielectric");
    addFloat(both, "alpha", 0.1f, 40);
    addFloat(both, "alpha_u", 0.1f, 41);
    expectInputError([&] { createBsdf(both); }, {"scene.xml", "alpha"});
    Properties half = bsdfProps("roughdielectric");
    addFloat(half, "alphaU", 0.1f, 42);
    expectInputError([&] { createBsdf(half); }, {"alpha_v"});
    Properties negative = bsdfProps("roughdielectric");
    addFloat(negative, "alpha", -0.2f, 43);
    expectInputError([&] { createBsdf(negative); }, {"scene.xml:43", "alpha", ">= 0"});
    Properties phong = bsdfProps("roughdielectric");
    addString(phong, "distribution", "phong", 44);
    expectInputError([&] { createBsdf(phong); }, {"scene.xml:44", "phong", "ggx"});
}

TEST(BsdfFactory, ConductorMaterialsAndDefaults) {
    const Vec3 wo(0, 0, 1);
    auto weight = [&](const BsdfRef& b) { return b->sample({}, wo, 0.5f, {0.5f, 0.5f})->weight; };
    // Mitsuba 3: a perfect mirror unless a material is named.
    EXPECT_NEAR(weight(createBsdf(bsdfProps("conductor", 3))).b, 1.0f, 1e-6f);
    // Mitsuba 0.5: copper.
    const Rgb cu = weight(createBsdf(bsdfProps("conductor", 0)));
    EXPECT_GT(cu.r, cu.b);
    Properties gold = bsdfProps("conductor");
    addString(gold, "material", "Au");
    addRgb(gold, "specular_reflectance", Rgb(0.5f));
    const Rgb au = weight(createBsdf(gold));
    EXPECT_GT(au.r, au.b);
    EXPECT_LT(au.r, 0.5f);
    Properties explicitIor = bsdfProps("conductor");
    addRgb(explicitIor, "eta", Rgb(1.5f));
    addRgb(explicitIor, "k", Rgb(0.0f));
    EXPECT_NEAR(weight(createBsdf(explicitIor)).g, fresnelDielectric(1.0f, 1.5f).reflectance,
                1e-5f);
    Properties unknown = bsdfProps("roughconductor");
    addString(unknown, "material", "Kryptonite", 50);
    expectInputError([&] { createBsdf(unknown); }, {"scene.xml:50", "Kryptonite", "Au"});
    Properties rough = bsdfProps("roughconductor");
    addString(rough, "material", "Al");
    addFloat(rough, "alpha", 0.2f);
    EXPECT_EQ(createBsdf(rough)->lobes(), kLobeGlossy | kLobeReflection);
}

TEST(BsdfFactory, PlasticsInBothDialects) {
    const auto smooth = createBsdf(bsdfProps("plastic"));
    EXPECT_EQ(smooth->lobes(), kLobeDelta | kLobeDiffuse | kLobeReflection);
    Properties old = bsdfProps("roughplastic", 0);
    addRgb(old, "diffuseReflectance", Rgb(0.07f, 0.09f, 0.13f));
    addFloat(old, "intIOR", 2.0f);
    addFloat(old, "alpha", 0.05f);
    const auto rough = createBsdf(old);
    EXPECT_EQ(rough->lobes(), kLobeGlossy | kLobeDiffuse | kLobeReflection);
    EXPECT_NEAR(rough->albedo({}).b, 1.0f, 1e-6f);  // clamp(0.13 + 1)
    Properties aniso = bsdfProps("roughplastic");
    addFloat(aniso, "alpha_u", 0.1f, 60);
    addFloat(aniso, "alpha_v", 0.2f, 61);
    expectInputError([&] { createBsdf(aniso); }, {"scene.xml:60", "isotropic"});
    Properties matched = bsdfProps("plastic");
    addFloat(matched, "int_ior", 1.000277f, 62);
    expectInputError([&] { createBsdf(matched); }, {"int_ior", "differ"});
}

TEST(BsdfFactory, NullAndTwoSided) {
    EXPECT_TRUE(createBsdf(bsdfProps("null"))->isNull());
    Properties two = bsdfProps("twosided");
    addChild(two, createBsdf(bsdfProps("diffuse")));
    const auto bsdf = createBsdf(two);
    EXPECT_GT(bsdf->eval({}, Vec3(0, 0, -1), Vec3(0, 0, -1)).r, 0.0f);
    expectInputError([] { createBsdf(bsdfProps("twosided")); }, {"scene.xml:20", "twosided"});
    Properties glass = bsdfProps("twosided");
    addChild(glass, createBsdf(bsdfProps("dielectric")));
    expectInputError([&] { createBsdf(glass); }, {"transmission"});
}

}  // namespace
}  // namespace ears
