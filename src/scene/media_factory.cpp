#include "scene/media_factory.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "core/error.h"
#include "core/log.h"
#include "media/blend_phase.h"
#include "media/heterogeneous_medium.h"
#include "media/homogeneous_medium.h"
#include "media/medium.h"
#include "media/phase_function.h"
#include "media/rayleigh_phase.h"
#include "media/tabulated_phase.h"
#include "media/vdb_grid.h"
#include "media/vol_grid.h"
#include "media/volume_grid.h"

namespace ears {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
            return false;
    return true;
}

// "[lo, hi]" in the shortest form that keeps the values.
std::string formatRange(float lo, float hi) {
    char text[64];
    std::snprintf(text, sizeof text, "[%g, %g]", double(lo), double(hi));
    return text;
}

PhaseRef phaseOrIsotropic(const Properties& props) {
    if (PhaseRef p = props.getPhase()) return p;
    return std::make_shared<IsotropicPhase>();
}

void checkNonNegative(const Properties& props, std::string_view name, const Rgb& v) {
    for (int c = 0; c < 3; ++c)
        if (!(v[c] >= 0) || !std::isfinite(v[c]))
            props.failParam(name, "must be finite and non-negative");
}

// A field parameter given either as a nested <volume> or as a plain RGB/float value.
std::shared_ptr<const VolumeGrid> volumeOrConstant(const Properties& props, Names names,
                                                   std::optional<Rgb> def) {
    if (auto v = props.getVolume(names)) return v;
    if (props.has(names)) return VolumeGrid::makeConstant(props.getRgb(names));
    if (def) return VolumeGrid::makeConstant(*def);
    return nullptr;
}

// Mitsuba 0.6 `method` / `stepSize` selected ray marching (biased) or Woodcock tracking;
// both are replaced here by unbiased tracking over a majorant grid.
void acceptIgnoredTrackingParameters(const Properties& props) {
    const bool hasMethod = props.has({"method"});
    const bool hasStep = props.has({"stepSize", "step_size"});
    if (hasMethod) (void)props.getString({"method"}, "");
    if (hasStep) (void)props.getFloat({"stepSize", "step_size"}, 0.0f);
    if (hasMethod || hasStep)
        logInfo(formatLocation(props.location().file, props.location().line,
                               "medium: 'method' and 'stepSize' are ignored; free-flight "
                               "sampling uses unbiased delta/ratio tracking over a majorant "
                               "grid"));
    (void)props.getBool({"sample_emitters"}, true);
    (void)props.getBool({"has_spectral_extinction"}, true);
}

std::shared_ptr<const Medium> createHomogeneous(const Properties& props) {
    const float scale = props.getFloat({"scale", "densityMultiplier"}, 1.0f);
    if (!(scale >= 0) || !std::isfinite(scale)) props.failParam("scale", "must be >= 0");
    const bool hasAS = props.has({"sigma_a", "sigmaA"}) || props.has({"sigma_s", "sigmaS"});
    const bool hasTAlbedo = props.has({"sigma_t", "sigmaT"}) || props.has({"albedo"});
    if (hasAS && hasTAlbedo)
        props.fail(
            "homogeneous medium: give either sigma_a/sigma_s or sigma_t/albedo, "
            "not both");
    const Rgb Le = props.getRgb({"radiance", "Le", "emission"}, Rgb(0.0f)) *
                   props.getFloat({"emission_scale", "Lescale"}, 1.0f);
    checkNonNegative(props, "radiance", Le);
    const PhaseRef phase = phaseOrIsotropic(props);
    try {
        if (hasAS) {
            const Rgb sa = props.getRgb({"sigma_a", "sigmaA"}, Rgb(0.0f));
            const Rgb ss = props.getRgb({"sigma_s", "sigmaS"}, Rgb(0.0f));
            checkNonNegative(props, "sigma_a", sa);
            checkNonNegative(props, "sigma_s", ss);
            return std::make_shared<HomogeneousMedium>(sa * scale, ss * scale, phase, Le);
        }
        // Mitsuba 3's defaults.
        const Rgb st = props.getRgb({"sigma_t", "sigmaT"}, Rgb(1.0f));
        const Rgb albedo = props.getRgb({"albedo"}, Rgb(0.75f));
        checkNonNegative(props, "sigma_t", st);
        for (int c = 0; c < 3; ++c)
            if (!(albedo[c] >= 0 && albedo[c] <= 1))
                props.failParam("albedo", "must lie in [0, 1]");
        return HomogeneousMedium::fromAlbedo(st * scale, albedo, phase, Le);
    } catch (const std::invalid_argument& e) {
        props.fail(std::string("homogeneous medium: ") + e.what());
    }
}

std::shared_ptr<const Medium> createHeterogeneous(const Properties& props) {
    // Mitsuba 0.5/0.6 name the extinction grid `density`, Mitsuba 3 `sigma_t`; the name
    // also selects that dialect's .vol placement defaults (see volume_grid.h).
    const bool legacy = props.has({"density"});
    const auto density = legacy ? volumeOrConstant(props, {"density"}, std::nullopt)
                                : volumeOrConstant(props, {"sigma_t", "sigmaT"}, Rgb(1.0f));
    const auto albedo = volumeOrConstant(props, {"albedo"}, Rgb(0.75f));
    const auto emission = volumeOrConstant(props, {"radiance", "Le", "emission"}, Rgb(0.0f));
    const Transform toWorld = props.getTransform({"to_world", "toWorld"});
    acceptIgnoredTrackingParameters(props);
    (void)props.getVector({"orientation"}, Vec3(0.0f));  // 0.6 microflake media only

    HeterogeneousMediumDesc desc;
    if (legacy) {
        desc.density = density->place(toWorld, false);
    } else {
        // Mitsuba 3: the medium exists only inside the box of its sigma_t volume.
        if (density->kind == VolumeGrid::Kind::Constant && !props.getVolume({"sigma_t", "sigmaT"}))
            logInfo(formatLocation(props.location().file, props.location().line,
                                   "heterogeneous medium: a constant sigma_t without a "
                                   "<volume> fills only the unit cube [0, 1]^3, as in "
                                   "Mitsuba 3 (a homogeneous medium fills its shape)"));
        desc.density = density->placeBounded(toWorld);
    }
    desc.albedo = albedo->place(toWorld, !legacy);
    desc.emission = emission->place(toWorld, !legacy);
    desc.scale = props.getFloat({"scale", "densityMultiplier"}, 1.0f);
    desc.emissionScale = props.getFloat({"emission_scale", "Lescale"}, 1.0f);
    desc.phase = phaseOrIsotropic(props);
    desc.majorantResolution = props.getInt({"majorant_resolution"}, 0);
    if (!(desc.scale >= 0) || !std::isfinite(desc.scale)) props.failParam("scale", "must be >= 0");
    // The checks a homogeneous medium makes, over the whole field (the medium used to clamp
    // an albedo outside [0, 1] and read a negative radiance as 0). An albedo grid computed
    // as sigma_s / sigma_t may overshoot 1 by rounding: up to 1 % over is clamped with a
    // warning, as slightly negative densities are.
    const Rgb albedoLo = desc.albedo.minValue(), albedoHi = desc.albedo.maxValue();
    const std::string span = formatRange(albedoLo.minValue(), albedoHi.maxValue());
    for (int c = 0; c < 3; ++c)
        if (!(albedoLo[c] >= 0) || !(albedoHi[c] <= 1.01f))
            props.failParam("albedo",
                            "must lie in [0, 1] everywhere (its values span " + span + ")");
    if (albedoHi.maxValue() > 1)
        props.warn("albedo values span " + span + "; those above 1 are clamped to 1");
    if (!(desc.emissionScale >= 0) || !std::isfinite(desc.emissionScale))
        props.failParam("emission_scale", "must be finite and >= 0");
    const Rgb emissionLo = desc.emission.minValue(), emissionHi = desc.emission.maxValue();
    for (int c = 0; c < 3; ++c)
        if (!(emissionLo[c] >= 0) || !std::isfinite(emissionHi[c] * desc.emissionScale))
            props.failParam("radiance",
                            "must be non-negative everywhere, and finite times emission_scale "
                            "(its values span " +
                                formatRange(emissionLo.minValue(), emissionHi.maxValue()) + ")");
    if (desc.majorantResolution < 0 || desc.majorantResolution > 256)
        props.failParam("majorant_resolution", "must lie in [0, 256] (0 = adaptive)");
    try {
        return std::make_shared<HeterogeneousMedium>(std::move(desc));
    } catch (const std::invalid_argument& e) {
        props.fail(std::string("heterogeneous medium: ") + e.what() +
                   (density->filename.empty() ? "" : " (" + density->filename + ")"));
    }
}

std::shared_ptr<VolumeGrid> loadGridFile(const Properties& props, const std::string& path,
                                         bool forceVdb) {
    try {
        if (forceVdb || endsWith(path, ".vdb")) {
            const std::string name = props.getString({"grid", "grid_name", "gridName"}, "density");
            VdbGrid g = loadVdbGrid(path, name);
            return VolumeGrid::makeVdb(g.grid, g.unitToWorld, path);
        }
    } catch (const InputError& e) {
        props.fail(e.what());  // the reader's error, at the element's line
    }
    VolFile f;
    try {
        f = readVolFile(path);
    } catch (const InputError& e) {
        props.fail(e.what());
    }
    // Mitsuba 0.5/0.6: `min` and `max` together replace the box stored in the file.
    if (props.has({"min"}) && props.has({"max"})) {
        f.bounds.lo = props.getPoint({"min"}, f.bounds.lo);
        f.bounds.hi = props.getPoint({"max"}, f.bounds.hi);
        if (!(f.bounds.hi.x > f.bounds.lo.x && f.bounds.hi.y > f.bounds.lo.y &&
              f.bounds.hi.z > f.bounds.lo.z))
            props.fail("gridvolume: 'max' must exceed 'min' on every axis");
    }
    return VolumeGrid::makeVol(f.grid, f.bounds, path);
}

PhaseRef createTabulatedPhase(const Properties& props) {
    // Mitsuba 3: `values` is one string of numbers separated by commas and/or spaces.
    const std::string text = props.getString({"values"});
    std::vector<double> values;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t end = text.find_first_of(", \t\n\r", pos);
        const std::string token = text.substr(pos, end == std::string::npos ? end : end - pos);
        pos = end == std::string::npos ? text.size() : end + 1;
        if (token.empty()) continue;
        char* stop = nullptr;
        const double v = std::strtod(token.c_str(), &stop);
        if (stop != token.c_str() + token.size() || !std::isfinite(v) || v < 0)
            props.failParam("values",
                            "expected finite non-negative numbers separated by "
                            "commas or spaces, got '" +
                                token + "'");
        values.push_back(v);
    }
    try {
        return std::make_shared<TabulatedPhase>(std::move(values));
    } catch (const std::invalid_argument& e) {
        props.failParam("values", e.what());
    }
}

PhaseRef createBlendPhase(const Properties& props) {
    if (props.getVolume({"weight"}))
        props.failParam("weight", "only a constant weight is supported, not a volume");
    if (props.has({"weight"}) && !props.getTexture({"weight"}, Rgb(0.5f))->isConstant())
        props.failParam("weight", "only a constant weight is supported, not a texture");
    const float weight = props.getFloat({"weight"}, 0.5f);
    if (!(weight >= 0.0f && weight <= 1.0f)) props.failParam("weight", "must lie in [0, 1]");
    const std::vector<PhaseRef> phases = props.getPhases();
    if (phases.size() != 2)
        props.fail("blendphase needs exactly two nested phase functions, got " +
                   std::to_string(phases.size()));
    return std::make_shared<BlendPhase>(phases[0], phases[1], weight);
}

}  // namespace

const std::vector<std::string>& knownMediumTypes() {
    static const std::vector<std::string> types = {"homogeneous", "heterogeneous"};
    return types;
}
const std::vector<std::string>& knownPhaseTypes() {
    static const std::vector<std::string> types = {"isotropic", "hg", "rayleigh", "tabphase",
                                                   "blendphase"};
    return types;
}
const std::vector<std::string>& knownVolumeTypes() {
    static const std::vector<std::string> types = {"gridvolume", "constvolume", "vdb"};
    return types;
}

std::shared_ptr<const Medium> createMedium(const Properties& props) {
    const std::string& type = props.pluginType();
    if (type == "homogeneous") return createHomogeneous(props);
    if (type == "heterogeneous") return createHeterogeneous(props);
    props.fail("unknown medium type '" + type + "' (known: " + joinNames(knownMediumTypes()) + ")");
}

std::shared_ptr<const PhaseFunction> createPhase(const Properties& props) {
    const std::string& type = props.pluginType();
    if (type == "isotropic") return std::make_shared<IsotropicPhase>();
    if (type == "hg") {
        if (!props.has({"g"}))
            props.warn("hg: 'g' not given, using 0 (Mitsuba 0.6's default; Mitsuba 3 uses 0.8)");
        const float g = props.getFloat({"g"}, 0.0f);
        if (!(g > -1.0f && g < 1.0f)) props.failParam("g", "must lie strictly between -1 and 1");
        return std::make_shared<HenyeyGreenstein>(g);
    }
    if (type == "rayleigh") return std::make_shared<RayleighPhase>();
    if (type == "tabphase") return createTabulatedPhase(props);
    if (type == "blendphase") return createBlendPhase(props);
    if (type == "sggx")
        props.fail("phase function 'sggx' (microflake media) is not supported (known: " +
                   joinNames(knownPhaseTypes()) + ")");
    props.fail("unknown phase function type '" + type +
               "' (known: " + joinNames(knownPhaseTypes()) + ")");
}

std::shared_ptr<const VolumeGrid> createVolume(const Properties& props) {
    const std::string& type = props.pluginType();
    if (type == "constvolume") {
        const Rgb value = props.getRgb({"value"}, Rgb(1.0f));
        checkNonNegative(props, "value", value);
        auto v = VolumeGrid::makeConstant(value);
        // Mitsuba 3: places the box of a heterogeneous medium's sigma_t (placeBounded).
        v->toWorld = props.getTransform({"to_world", "toWorld"});
        return v;
    }
    if (type == "gridvolume" || type == "vdb" || type == "vdbvolume") {
        const std::string path = props.resolvePath(props.getString({"filename"}));
        auto v = loadGridFile(props, path, type != "gridvolume");
        v->toWorld = props.getTransform({"to_world", "toWorld"});
        if (props.has({"use_grid_bbox"})) v->useGridBbox = props.getBool({"use_grid_bbox"}, false);
        (void)props.getBool({"sendData", "send_data"}, false);
        const std::string filter = props.getString({"filter_type"}, "trilinear");
        if (filter != "trilinear" && filter != "nearest")
            props.failParam("filter_type",
                            "expected 'trilinear' or 'nearest', got '" + filter + "'");
        v->nearest = filter == "nearest";
        // RGB rendering: `raw` (no spectral upsampling) changes nothing; `accel` is a
        // lookup-speed hint of Mitsuba 3's.
        (void)props.getBool({"raw"}, false);
        (void)props.getBool({"accel"}, true);
        const std::string wrap = props.getString({"wrap_mode"}, "clamp");
        if (wrap != "clamp")
            props.failParam("wrap_mode", "only 'clamp' is supported, got '" + wrap + "'");
        return v;
    }
    props.fail("unknown volume type '" + type + "' (known: " + joinNames(knownVolumeTypes()) + ")");
}

}  // namespace ears
