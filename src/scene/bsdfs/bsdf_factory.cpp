// createBsdf: builds BSDFs from scene-file properties in both Mitsuba dialects
// (snake_case 3.x names first, camelCase 0.5 names second), with Mitsuba 3's defaults.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/bsdfs/blend.h"
#include "scene/bsdfs/conductor.h"
#include "scene/bsdfs/dielectric.h"
#include "scene/bsdfs/diffuse.h"
#include "scene/bsdfs/ior_tables.h"
#include "scene/bsdfs/mask.h"
#include "scene/bsdfs/microfacet.h"
#include "scene/bsdfs/null_bsdf.h"
#include "scene/bsdfs/plastic.h"
#include "scene/bsdfs/rough_conductor.h"
#include "scene/bsdfs/rough_dielectric.h"
#include "scene/bsdfs/rough_plastic.h"
#include "scene/bsdfs/thin_dielectric.h"
#include "scene/bsdfs/two_sided.h"
#include "scene/factories.h"
#include "scene/loader/properties_impl.h"

namespace ears {

namespace {

const Names kIntIor = {"int_ior", "intIOR"};
const Names kExtIor = {"ext_ior", "extIOR"};
const Names kSpecularReflectance = {"specular_reflectance", "specularReflectance"};
const Names kSpecularTransmittance = {"specular_transmittance", "specularTransmittance"};
const Names kDiffuseReflectance = {"diffuse_reflectance", "diffuseReflectance"};

// The name under which the parameter was actually given (for error locations), else the
// first accepted name.
std::string givenName(const Properties& props, Names names) {
    for (std::string_view n : names) {
        if (props.has({n})) return std::string(n);
    }
    return std::string(*names.begin());
}

std::optional<float> parseNumber(const std::string& s) {
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    const float v = std::strtof(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') return std::nullopt;
    return v;
}

// An IOR given as a number or as one of Mitsuba's material names.
float readIor(const Properties& props, Names names, const std::string& defaultName) {
    if (!props.has(names)) return *lookupDielectricIor(defaultName);
    // Every parameter kind has a text form: a name like "water" or a number like "1.33".
    const std::string text = props.getString(names);
    std::optional<float> v = lookupDielectricIor(text);
    if (!v) v = parseNumber(text);
    if (!v) {
        props.failParam(givenName(props, names),
                        "unknown IOR \"" + text +
                            "\"; expected a number or one of: " + knownDielectricIorNames());
    }
    if (!(*v > 0) || !std::isfinite(*v)) {
        props.failParam(givenName(props, names),
                        "expected a positive index of refraction, got " + text);
    }
    return *v;
}

// interior / exterior IOR.
float readRelativeIor(const Properties& props, const std::string& defaultInterior,
                      bool mustDiffer) {
    const float intIor = readIor(props, kIntIor, defaultInterior);
    const float extIor = readIor(props, kExtIor, "air");
    if (mustDiffer && intIor == extIor) {
        props.failParam(givenName(props, kIntIor), "the interior and exterior IORs must differ");
    }
    return intIor / extIor;
}

MicrofacetDistribution readDistribution(const Properties& props, bool allowAnisotropic) {
    MicrofacetType type = MicrofacetType::Beckmann;  // Mitsuba's default
    const std::string name = props.getString({"distribution"}, "beckmann");
    if (!parseMicrofacetType(name, &type)) {
        props.failParam("distribution",
                        "unsupported distribution \"" + name + "\"; expected beckmann or ggx");
    }
    const Names alphaU = {"alpha_u", "alphaU"};
    const Names alphaV = {"alpha_v", "alphaV"};
    float au = 0.1f, av = 0.1f;
    if (props.has({"alpha"})) {
        if (props.has(alphaU) || props.has(alphaV)) {
            props.failParam("alpha", "give either alpha or alpha_u/alpha_v, not both");
        }
        au = av = props.getFloat({"alpha"});
    } else if (props.has(alphaU) || props.has(alphaV)) {
        if (!allowAnisotropic) {
            props.failParam(givenName(props, alphaU), "this BSDF supports only an isotropic alpha");
        }
        if (!props.has(alphaU) || !props.has(alphaV)) {
            props.failParam(props.has(alphaU) ? "alpha_v" : "alpha_u",
                            "alpha_u and alpha_v must be given together");
        }
        au = props.getFloat(alphaU);
        av = props.getFloat(alphaV);
    }
    if (!(au >= 0) || !(av >= 0) || !std::isfinite(au) || !std::isfinite(av)) {
        props.failParam(
            props.has({"alpha"}) ? "alpha" : givenName(props, au >= 0 ? alphaV : alphaU),
            "expected a finite roughness alpha >= 0");
    }
    if (!allowAnisotropic && au != av) {
        props.failParam("alpha_u", "this BSDF supports only an isotropic alpha");
    }
    const bool visible = props.getBool({"sample_visible", "sampleVisible"}, true);
    return MicrofacetDistribution(type, au, av, visible);
}

// eta and k of a conductor relative to the exterior medium.
ComplexIor readConductorIor(const Properties& props) {
    // Mitsuba 3 defaults to a perfect mirror, Mitsuba 0.5 to copper.
    const bool mitsuba3 = props.impl().sceneMajorVersion >= 2;
    const std::string material = props.getString({"material"}, mitsuba3 ? "none" : "Cu");
    ComplexIor ior{Rgb(0.0f), Rgb(1.0f)};  // "none": a perfect mirror
    if (props.has({"eta"}) || props.has({"k"})) {
        if (props.has({"material"}) && material != "none") {
            props.failParam("material", "give either eta/k or material, not both");
        }
        ior.eta = props.getRgb({"eta"}, Rgb(0.0f));
        ior.k = props.getRgb({"k"}, Rgb(1.0f));
    } else if (material != "none") {
        const auto preset = lookupConductorIor(material);
        if (!preset) {
            props.failParam("material", "unknown conductor \"" + material +
                                            "\"; expected one of: " + knownConductorNames());
        }
        ior = *preset;
    }
    // Mitsuba 0.5's exterior IOR of a conductor (number or dielectric name).
    if (props.has({"ext_eta", "extEta"})) {
        const float ext = readIor(props, {"ext_eta", "extEta"}, "air");
        ior.eta = ior.eta / ext;
        ior.k = ior.k / ext;
    }
    return ior;
}

BsdfRef makeTwoSided(const Properties& props) {
    const auto children = props.getBsdfs();
    if (children.empty() || children.size() > 2) {
        props.fail("twosided expects one or two nested BSDFs, got " +
                   std::to_string(children.size()));
    }
    for (const auto& child : children) {
        if (child->lobes() & (kLobeTransmission | kLobeNull)) {
            props.fail("twosided accepts only reflection models (no transmission)");
        }
    }
    return std::make_shared<TwoSidedBsdf>(children[0],
                                          children.size() == 2 ? children[1] : nullptr);
}

BsdfRef makeBlend(const Properties& props) {
    const auto children = props.getBsdfs();
    if (children.size() != 2) {
        props.fail("blendbsdf expects exactly two nested BSDFs, got " +
                   std::to_string(children.size()));
    }
    return std::make_shared<BlendBsdf>(props.getTexture({"weight"}, Rgb(0.5f)), children[0],
                                       children[1]);
}

BsdfRef makeMask(const Properties& props) {
    const auto nested = props.getBsdf();
    if (!nested) props.fail("mask expects a nested BSDF");
    return std::make_shared<MaskBsdf>(props.getTexture({"opacity"}, Rgb(0.5f)), nested);
}

}  // namespace

const std::vector<std::string>& knownBsdfTypes() {
    static const std::vector<std::string> types = {
        "diffuse",   "dielectric",     "thindielectric", "roughdielectric",
        "conductor", "roughconductor", "plastic",        "roughplastic",
        "null",      "twosided",       "blendbsdf",      "mask"};
    return types;
}

BsdfRef createBsdf(const Properties& props) {
    const std::string& type = props.pluginType();
    if (type == "diffuse") {
        return std::make_shared<DiffuseBsdf>(props.getTexture({"reflectance"}, Rgb(0.5f)));
    }
    if (type == "dielectric" || type == "thindielectric") {
        const float eta = readRelativeIor(props, "bk7", false);
        auto r = props.getTexture(kSpecularReflectance, Rgb(1.0f));
        auto t = props.getTexture(kSpecularTransmittance, Rgb(1.0f));
        if (type == "dielectric") return std::make_shared<DielectricBsdf>(eta, r, t);
        return std::make_shared<ThinDielectricBsdf>(eta, r, t);
    }
    if (type == "roughdielectric") {
        const float eta = readRelativeIor(props, "bk7", false);
        const MicrofacetDistribution distr = readDistribution(props, true);
        return std::make_shared<RoughDielectricBsdf>(
            eta, distr, props.getTexture(kSpecularReflectance, Rgb(1.0f)),
            props.getTexture(kSpecularTransmittance, Rgb(1.0f)));
    }
    if (type == "conductor") {
        const ComplexIor ior = readConductorIor(props);
        return std::make_shared<ConductorBsdf>(ior.eta, ior.k,
                                               props.getTexture(kSpecularReflectance, Rgb(1.0f)));
    }
    if (type == "roughconductor") {
        const ComplexIor ior = readConductorIor(props);
        const MicrofacetDistribution distr = readDistribution(props, true);
        return std::make_shared<RoughConductorBsdf>(
            ior.eta, ior.k, distr, props.getTexture(kSpecularReflectance, Rgb(1.0f)));
    }
    if (type == "plastic" || type == "roughplastic") {
        const float eta = readRelativeIor(props, "polypropylene", true);
        auto diffuse = props.getTexture(kDiffuseReflectance, Rgb(0.5f));
        auto specular = props.getTexture(kSpecularReflectance, Rgb(1.0f));
        const bool nonlinear = props.getBool({"nonlinear"}, false);
        if (type == "plastic") {
            return std::make_shared<PlasticBsdf>(eta, diffuse, specular, nonlinear);
        }
        const MicrofacetDistribution distr = readDistribution(props, false);
        return std::make_shared<RoughPlasticBsdf>(eta, distr, diffuse, specular, nonlinear);
    }
    if (type == "null") return std::make_shared<NullBsdf>();
    if (type == "twosided") return makeTwoSided(props);
    if (type == "blendbsdf") return makeBlend(props);
    if (type == "mask") return makeMask(props);

    std::string known;
    for (const auto& t : knownBsdfTypes()) known += (known.empty() ? "" : ", ") + t;
    props.fail("unknown BSDF type \"" + type + "\"; known types: " + known);
}

}  // namespace ears
