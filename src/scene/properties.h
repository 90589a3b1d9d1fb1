// The parameters of one scene-file element (a plugin instance), as the loader hands them
// to the factories of BSDFs, textures, emitters, shapes, media and the integrator.
//
// Every lookup takes a list of accepted names so both Mitsuba dialects work
// ({"max_depth", "maxDepth"}); the first present name wins. Each lookup marks the parameter
// as used; whatever was never looked up is reported as a warning. Errors throw InputError
// naming the scene file, the line, the element and what was expected.
#pragma once

#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "scene/texture.h"

namespace ears {

class Bsdf;
class Emitter;
class Medium;
class PhaseFunction;
struct VolumeGrid;

using Names = std::initializer_list<std::string_view>;

class Properties {
public:
    struct Location {
        std::string file;
        int line = 0;
    };

    Properties(std::string tag, std::string pluginType, Location where);
    ~Properties();
    Properties(Properties&&) noexcept;
    Properties& operator=(Properties&&) noexcept;

    const std::string& tag() const { return tag_; }          // "bsdf", "shape", ...
    const std::string& pluginType() const { return type_; }  // "diffuse", "obj", ...
    const std::string& id() const { return id_; }
    void setId(std::string id) { id_ = std::move(id); }
    const Location& location() const { return where_; }

    bool has(Names names) const;

    // Typed lookups. The overloads without a default throw when the parameter is missing.
    float getFloat(Names names, float def) const;
    float getFloat(Names names) const;
    int getInt(Names names, int def) const;
    bool getBool(Names names, bool def) const;
    std::string getString(Names names, const std::string& def) const;
    std::string getString(Names names) const;
    Vec3 getPoint(Names names, Vec3 def) const;
    Vec3 getVector(Names names, Vec3 def) const;
    Transform getTransform(Names names, const Transform& def = Transform()) const;
    // An RGB value given as rgb, srgb, spectrum (constant or wavelength:value list) or float.
    Rgb getRgb(Names names, Rgb def) const;
    Rgb getRgb(Names names) const;
    // A texture (nested or referenced), or a constant given as any RGB form.
    TextureRef getTexture(Names names, Rgb def) const;
    TextureRef getTexture(Names names) const;

    // Nested or referenced child objects (unnamed children are also found here).
    std::shared_ptr<const Bsdf> getBsdf() const;                // first child BSDF, or null
    std::vector<std::shared_ptr<const Bsdf>> getBsdfs() const;  // all, in order (twosided, blend)
    std::shared_ptr<Emitter> getEmitter() const;                // first child emitter, or null
    // Named medium references: "interior", "exterior" (shapes) or the sensor's medium ("").
    const Medium* getMedium(std::string_view name) const;
    std::shared_ptr<const PhaseFunction> getPhase() const;
    // All child phase functions in the alphanumeric order of their `name` attributes (how
    // Mitsuba 3's blendphase assigns its two components); unnamed ones keep file order.
    std::vector<std::shared_ptr<const PhaseFunction>> getPhases() const;
    // Volume data children (`<volume name="density" type="gridvolume">`), by name.
    std::shared_ptr<const VolumeGrid> getVolume(Names names) const;

    // Resolves a file name against the scene's search paths (the scene file's folder and
    // <path> entries). Throws naming every path tried.
    std::string resolvePath(const std::string& filename) const;

    [[noreturn]] void fail(const std::string& message) const;
    // Like fail(), but names the offending parameter.
    [[noreturn]] void failParam(std::string_view name, const std::string& message) const;
    void warn(const std::string& message) const;
    // Warns once about each parameter that no lookup asked for.
    void warnUnused() const;

    // --- used by the loader to fill the bag ---
    struct Impl;
    Impl& impl() { return *impl_; }
    const Impl& impl() const { return *impl_; }

private:
    std::string tag_, type_, id_;
    Location where_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ears
