// The private contents of a Properties bag: typed parameter values as the loader parsed
// them and the already-built child objects. Only the loader and the factories of
// src/scene (shape and texture factories) look inside.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "scene/properties.h"
#include "scene/texture.h"

namespace ears {

class Shape;

// What kind of scene-file element a parameter came from; lookups accept compatible kinds
// (an integer where a float is asked for, a float where an RGB value is asked for).
enum class ParamKind { Float, Integer, Boolean, String, Rgb, Point, Vector, Transform };

struct Param {
    std::string name;
    ParamKind kind = ParamKind::String;
    std::string tag;   // element name in the file ("rgb", "spectrum", ...), for messages
    std::string text;  // the value attribute as written (after $-substitution)
    int line = 0;
    double number = 0;  // Float / Integer / Boolean
    Rgb rgb;            // Rgb (also filled for Float: a grey value)
    Vec3 vec;           // Point / Vector
    Transform transform;
    mutable bool used = false;
};

// A built child object, nested in the element or referenced with <ref>.
struct Child {
    std::string name;  // the `name` attribute ("" when absent)
    std::string tag;   // "bsdf", "texture", "emitter", "medium", "phase", "volume", "shape"
    std::string id;    // the referenced or declared id, for messages
    int line = 0;
    std::shared_ptr<const Bsdf> bsdf;
    TextureRef texture;
    std::shared_ptr<Emitter> emitter;
    std::shared_ptr<const Medium> medium;
    std::shared_ptr<const PhaseFunction> phase;
    std::shared_ptr<const VolumeGrid> volume;
    mutable bool used = false;
};

struct Properties::Impl {
    std::vector<Param> params;
    std::vector<Child> children;
    // Folders tried in order by resolvePath: the element's own file folder first, then the
    // scene-wide search paths at the time the element was read.
    std::vector<std::string> searchPaths;
    // The <scene version> major number: 0 for Mitsuba 0.x files, 2 or 3 for Mitsuba 3.
    int sceneMajorVersion = 0;

    // The name each looked-up parameter was written under, by the first (canonical) name of
    // its lookup, so that a message about `scale` says `densityMultiplier` when the scene
    // wrote that.
    mutable std::map<std::string, std::string, std::less<>> spelledAs;

    const Param* find(Names names) const;
    Param* find(Names names);
    void addParam(Param param);  // replaces an earlier parameter of the same name
    const Child* findChild(std::string_view tag, std::string_view name) const;
};

// The element as written in the file, e.g. `<bsdf type="diffuse" id="white">`, for messages.
std::string describeElement(const Properties& props);

}  // namespace ears
