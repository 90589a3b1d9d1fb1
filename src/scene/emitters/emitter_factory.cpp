// Builds emitters from scene-file properties. Accepts both Mitsuba dialects' parameter
// names (0.5/0.6 camelCase, 3.x snake_case); defaults follow Mitsuba's documentation.
#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "scene/emitters/area_emitter.h"
#include "scene/emitters/constant_emitter.h"
#include "scene/emitters/directional_emitter.h"
#include "scene/emitters/envmap_emitter.h"
#include "scene/emitters/point_emitter.h"
#include "scene/emitters/spot_emitter.h"
#include "scene/factories.h"

namespace ears {

namespace {

// The spelling the scene file actually used, so messages quote the user's own words.
std::string_view writtenName(const Properties& props, Names names) {
    for (std::string_view n : names)
        if (props.has({n})) return n;
    return *names.begin();
}

// Mitsuba's point-like lights take either an explicit vector or a to_world transform;
// both at once is ambiguous, so it is an error (as in Mitsuba 3).
void rejectBoth(const Properties& props, Names first) {
    if (props.has(first) && props.has({"to_world", "toWorld"}))
        props.failParam(writtenName(props, first), "give either '" +
                                                       std::string(writtenName(props, first)) +
                                                       "' or a to_world transform, not both");
}

EmitterRef makeArea(const Properties& props) {
    return std::make_shared<AreaEmitter>(props.getTexture({"radiance"}, Rgb(1.0f)));
}

EmitterRef makePoint(const Properties& props) {
    rejectBoth(props, {"position"});
    const Vec3 position = props.has({"position"})
                              ? props.getPoint({"position"}, Vec3(0.0f))
                              : props.getTransform({"to_world", "toWorld"}).applyPoint(Vec3(0.0f));
    return std::make_shared<PointEmitter>(position, props.getRgb({"intensity"}, Rgb(1.0f)));
}

EmitterRef makeSpot(const Properties& props) {
    if (props.has({"texture"}))
        props.failParam("texture", "projection textures on spot lights are not supported");
    const float cutoff = props.getFloat({"cutoff_angle", "cutoffAngle"}, 20.0f);
    const float beam = props.getFloat({"beam_width", "beamWidth"}, cutoff * 0.75f);
    if (!(cutoff > 0 && cutoff <= 180))
        props.failParam(writtenName(props, {"cutoff_angle", "cutoffAngle"}),
                        "expected an angle in (0, 180] degrees, got " + std::to_string(cutoff));
    if (!(beam > 0 && beam <= cutoff))
        props.failParam(writtenName(props, {"beam_width", "beamWidth"}),
                        "expected an angle in (0, cutoff_angle = " + std::to_string(cutoff) +
                            "] degrees, got " + std::to_string(beam));
    return std::make_shared<SpotEmitter>(props.getTransform({"to_world", "toWorld"}),
                                         props.getRgb({"intensity"}, Rgb(1.0f)), cutoff, beam);
}

EmitterRef makeDirectional(const Properties& props) {
    rejectBoth(props, {"direction"});
    const Vec3 direction =
        props.has({"direction"})
            ? props.getVector({"direction"}, Vec3(0, 0, 1))
            : props.getTransform({"to_world", "toWorld"}).applyVector(Vec3(0, 0, 1));
    if (!(lengthSquared(direction) > 0) || !isFinite(direction))
        props.failParam(writtenName(props, {"direction", "to_world", "toWorld"}),
                        "the light's direction must be a finite, nonzero vector");
    return std::make_shared<DirectionalEmitter>(direction, props.getRgb({"irradiance"}, Rgb(1.0f)));
}

EmitterRef makeConstant(const Properties& props) {
    return std::make_shared<ConstantEmitter>(props.getRgb({"radiance"}, Rgb(1.0f)));
}

EmitterRef makeEnvMap(const Properties& props) {
    const std::string path = props.resolvePath(props.getString({"filename"}));
    // Mitsuba 0.5's gamma override: 0 = detect, 1 = linear, -1 = sRGB.
    const float gamma = props.getFloat({"gamma"}, 0.0f);
    if (gamma != 0 && gamma != 1 && gamma != -1)
        props.failParam("gamma", "only 0 (automatic), 1 (linear) and -1 (sRGB) are supported");
    // Mitsuba 0.5's MIP-map cache file: irrelevant here, read so it is not reported unused.
    (void)props.getBool({"cache"}, false);
    if (props.getBool({"mis_compensation"}, false))
        props.warn("envmap: mis_compensation is not implemented and is ignored");
    const float scale = props.getFloat({"scale"}, 1.0f);
    const Transform toWorld = props.getTransform({"to_world", "toWorld"});
    try {
        Image image = readImage(path, gamma == 1);
        if (const size_t repaired = repairTexels(image))
            props.warn("envmap '" + path + "': " + std::to_string(repaired) +
                       " texel values were NaN, infinite or negative and were set to 0");
        return std::make_shared<EnvMapEmitter>(std::move(image), scale, toWorld);
    } catch (const InputError& e) {
        props.fail(e.what());  // adds the scene file and line
    }
}

struct EmitterType {
    const char* name;
    EmitterRef (*make)(const Properties&);
};

constexpr EmitterType kEmitterTypes[] = {
    {"area", makeArea},         {"point", makePoint},
    {"spot", makeSpot},         {"directional", makeDirectional},
    {"constant", makeConstant}, {"envmap", makeEnvMap},
};

}  // namespace

const std::vector<std::string>& knownEmitterTypes() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const EmitterType& t : kEmitterTypes) v.emplace_back(t.name);
        return v;
    }();
    return names;
}

EmitterRef createEmitter(const Properties& props) {
    for (const EmitterType& t : kEmitterTypes)
        if (props.pluginType() == t.name) return t.make(props);
    std::string known;
    for (const std::string& n : knownEmitterTypes()) known += (known.empty() ? "" : ", ") + n;
    props.fail("unknown emitter type '" + props.pluginType() + "' (known types: " + known + ")");
}

}  // namespace ears
