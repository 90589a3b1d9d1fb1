// Mitsuba XML scene loading: walks the document depth first, turns every element's
// parameters into a Properties bag, builds children before their parents through the
// plugin factories, and fills the Scene.
#include "scene/loader.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "scene/factories.h"
#include "scene/loader/properties_impl.h"
#include "scene/loader/settings_readers.h"
#include "scene/loader/spectrum.h"
#include "scene/loader/value_text.h"
#include "scene/media_factory.h"

namespace ears {

namespace {

namespace fs = std::filesystem;

// Every entry finite and within the float range, where points and directions are placed.
bool withinFloatRange(const Matrix4& m) {
    for (const auto& row : m.m)
        for (double v : row)
            if (!(std::fabs(v) <= double(std::numeric_limits<float>::max()))) return false;
    return true;
}

// One XML file (or string) being read, with what messages need to name positions in it.
struct Source {
    std::string name;  // shown in messages
    std::string dir;   // relative paths resolve against this folder first
    std::string text;
    std::vector<size_t> lineStarts;

    Source(std::string name_, std::string dir_, std::string text_)
        : name(std::move(name_)), dir(std::move(dir_)), text(std::move(text_)) {
        lineStarts.push_back(0);
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') lineStarts.push_back(i + 1);
    }
    int lineOf(ptrdiff_t offset) const {
        if (offset < 0) return 0;
        const auto it = std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(offset));
        return int(it - lineStarts.begin());
    }
    int lineOf(const pugi::xml_node& node) const { return lineOf(node.offset_debug()); }
};

// Elements that carry a single parameter value.
bool isParameterTag(const std::string& tag) {
    static const char* const tags[] = {"float", "integer", "boolean",   "string",
                                       "rgb",   "srgb",    "color",     "spectrum",
                                       "point", "vector",  "transform", "blackbody"};
    return std::find(std::begin(tags), std::end(tags), tag) != std::end(tags);
}

// Elements that become objects through a factory.
bool isObjectTag(const std::string& tag) {
    return tag == "bsdf" || tag == "texture" || tag == "emitter" || tag == "medium" ||
           tag == "phase" || tag == "volume";
}

// Elements that become settings of their parent (sensor, film, wrapping integrator).
bool isSettingsTag(const std::string& tag) {
    return tag == "film" || tag == "sampler" || tag == "rfilter" || tag == "integrator";
}

std::string nodeLabel(const pugi::xml_node& node) {
    std::string s = std::string("<") + node.name();
    for (const char* attr : {"type", "name", "id"}) {
        const pugi::xml_attribute a = node.attribute(attr);
        if (a) s += std::string(" ") + attr + "=\"" + a.value() + "\"";
    }
    return s + ">";
}

class SceneReader {
public:
    explicit SceneReader(const LoadOptions& options)
        : scene_(std::make_unique<Scene>()), options_(options) {
        for (const auto& [name, value] : options.defines) variables_[name] = value;
    }

    std::unique_ptr<Scene> read(Source source) {
        scene_->sourceFile = source.name;
        if (!source.dir.empty()) searchPaths_.push_back(source.dir);
        std::error_code ec;
        if (fs::is_regular_file(source.name, ec))
            includeStack_.push_back(fs::weakly_canonical(source.name, ec).string());
        readDocument(source, /*isInclude=*/false);
        scene_->integrator.typeWasDefaulted = !sawIntegrator_;
        if (!sawSensor_)
            logWarning(formatLocation(source.name, 0,
                                      "the scene has no <sensor>; "
                                      "using a default camera"));
        if (options_.filmWidth > 0 && options_.filmHeight > 0) {
            scene_->film.width = options_.filmWidth;
            scene_->film.height = options_.filmHeight;
            scene_->film.cropX = scene_->film.cropY = 0;
            scene_->film.cropWidth = scene_->film.cropHeight = 0;
        }
        // A -D the scene never declares nor uses is most likely a typo: say so.
        for (const auto& [name, value] : options_.defines)
            if (!mentionedVariables_.count(name))
                logWarning("-D " + name + "=" + value + ": " + source.name +
                           " neither declares <default name=\"" + name + "\"> nor uses $" + name +
                           "; the value is ignored");
        warnAboutUnusedMedia();
        scene_->build();
        return std::move(scene_);
    }

private:
    // A <medium> that neither the camera nor any shape's interior or exterior names is
    // never entered: the scene renders as if it were absent, most likely not what was meant
    // (a misspelt reference, or a shape that lost its medium).
    void warnAboutUnusedMedia() const {
        for (const DeclaredMedium& declared : declaredMedia_) {
            bool used = declared.medium == scene_->cameraMedium;
            for (const ShapeRef& shape : scene_->shapes)
                used = used || shape->interior == declared.medium ||
                       shape->exterior == declared.medium;
            if (!used)
                logWarning(formatLocation(
                    declared.file, declared.line,
                    "medium" + (declared.id.empty() ? std::string() : " '" + declared.id + "'") +
                        " is never entered: neither the sensor nor any shape's interior or "
                        "exterior refers to it, so it has no effect"));
        }
    }

    struct DeclaredMedium {
        const Medium* medium;
        std::string file;
        int line;
        std::string id;
    };
    std::vector<DeclaredMedium> declaredMedia_;

    std::unique_ptr<Scene> scene_;
    LoadOptions options_;
    std::map<std::string, std::string> variables_;
    // Declared by <default> or used as $name; filled by the (const) substitution.
    mutable std::set<std::string> mentionedVariables_;
    static constexpr int kMaxNesting = 64;  // element levels inside one object
    int nesting_ = 0;
    std::vector<std::string> searchPaths_;
    std::vector<std::string> includeStack_;
    std::map<std::string, Child> objects_;  // by id
    int majorVersion_ = 0;
    bool sawIntegrator_ = false;
    bool sawSensor_ = false;

    // --- errors -----------------------------------------------------------------------

    // The element whose children are being read, so that errors name it too.
    const Properties* parent_ = nullptr;

    [[noreturn]] void failAt(const Source& src, const pugi::xml_node& node,
                             const std::string& message) const {
        const std::string where = parent_ ? describeElement(*parent_) + ": " : std::string();
        throw InputError(
            formatLocation(src.name, src.lineOf(node), where + nodeLabel(node) + ": " + message));
    }

    // --- attributes and $-substitution ----------------------------------------------

    std::string substitute(const Source& src, const pugi::xml_node& node, const char* attrName,
                           const std::string& raw) const {
        std::string out;
        for (size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '$') {
                out += raw[i];
                continue;
            }
            size_t j = i + 1;
            while (j < raw.size() &&
                   (std::isalnum(static_cast<unsigned char>(raw[j])) || raw[j] == '_'))
                ++j;
            const std::string name = raw.substr(i + 1, j - i - 1);
            if (name.empty()) {
                out += '$';
                continue;
            }
            const auto it = variables_.find(name);
            mentionedVariables_.insert(name);
            if (it == variables_.end())
                failAt(src, node,
                       "undefined variable '$" + name + "' in attribute '" + attrName +
                           "' (declare it with <default name=\"" + name +
                           "\" value=\"...\"/> or pass -D " + name + "=...)");
            out += it->second;
            i = j - 1;
        }
        return out;
    }

    std::string attr(const Source& src, const pugi::xml_node& node, const char* name) const {
        const pugi::xml_attribute a = node.attribute(name);
        return a ? substitute(src, node, name, a.value()) : std::string();
    }

    std::string requiredAttr(const Source& src, const pugi::xml_node& node,
                             const char* name) const {
        if (!node.attribute(name))
            failAt(src, node, std::string("missing attribute '") + name + "'");
        return attr(src, node, name);
    }

    double numberAttr(const Source& src, const pugi::xml_node& node, const char* name,
                      double def) const {
        if (!node.attribute(name)) return def;
        const std::string text = attr(src, node, name);
        const auto v = parseNumber(text);
        if (!v)
            failAt(src, node,
                   std::string("expected a number in ") + node.name() + " '" + name + "', got '" +
                       text + "'");
        return *v;
    }

    std::vector<double> listAttr(const Source& src, const pugi::xml_node& node, const char* name,
                                 std::initializer_list<size_t> allowedSizes) const {
        const std::string text = attr(src, node, name);
        const auto list = parseNumberList(text);
        const bool sizeOk = list && std::find(allowedSizes.begin(), allowedSizes.end(),
                                              list->size()) != allowedSizes.end();
        if (!sizeOk) {
            std::string sizes;
            for (size_t n : allowedSizes)
                sizes += (sizes.empty() ? "" : " or ") + std::to_string(n);
            failAt(src, node,
                   std::string("expected ") + sizes + " numbers in " + node.name() + " '" + name +
                       "', got '" + text + "'");
        }
        return *list;
    }

    // x/y/z attributes or a "x, y, z" value attribute.
    Vec3 vectorAttrs(const Source& src, const pugi::xml_node& node, const char* valueAttr,
                     float def) const {
        if (node.attribute(valueAttr)) {
            const std::vector<double> v = listAttr(src, node, valueAttr, {3});
            return Vec3(float(v[0]), float(v[1]), float(v[2]));
        }
        return Vec3(float(numberAttr(src, node, "x", def)), float(numberAttr(src, node, "y", def)),
                    float(numberAttr(src, node, "z", def)));
    }

    // --- documents --------------------------------------------------------------------

    void readDocument(const Source& src, bool isInclude) {
        pugi::xml_document doc;
        const pugi::xml_parse_result result = doc.load_buffer(
            src.text.data(), src.text.size(), pugi::parse_default | pugi::parse_comments);
        if (!result)
            throw InputError(formatLocation(src.name, src.lineOf(result.offset),
                                            std::string("malformed XML: ") + result.description()));
        const pugi::xml_node root = doc.document_element();
        if (std::string(root.name()) != "scene")
            failAt(src, root, "expected the root element <scene>");
        if (!isInclude) {
            const std::string version = attr(src, root, "version");
            if (version.empty()) {
                logWarning(formatLocation(src.name, src.lineOf(root),
                                          "<scene> has no version; assuming Mitsuba 0.5"));
            } else {
                const auto major = parseNumber(version.substr(0, version.find('.')));
                // A whole number of a plausible size (the int conversion of a huge one is
                // undefined).
                if (!major || !(*major >= 0 && *major <= 1000) || *major != std::floor(*major))
                    failAt(src, root, "expected a version like 0.5.0, got '" + version + "'");
                majorVersion_ = int(*major);
            }
        }
        for (pugi::xml_node child = root.first_child(); child; child = child.next_sibling())
            if (child.type() == pugi::node_element) readTopLevel(src, child);
    }

    void readTopLevel(const Source& src, const pugi::xml_node& node) {
        const std::string tag = node.name();
        if (tag == "default") {
            const std::string name = requiredAttr(src, node, "name");
            // Command-line defines and earlier defaults win.
            if (!variables_.count(name)) variables_[name] = attr(src, node, "value");
            mentionedVariables_.insert(name);
        } else if (tag == "include") {
            readInclude(src, node);
        } else if (tag == "path") {
            fs::path dir(requiredAttr(src, node, "value"));
            if (dir.is_relative()) dir = fs::path(src.dir) / dir;
            searchPaths_.push_back(dir.lexically_normal().string());
        } else if (tag == "integrator") {
            readIntegratorElement(src, node);
        } else if (tag == "sensor") {
            readSensorElement(src, node);
        } else if (tag == "shape") {
            readShape(src, node);
        } else if (tag == "emitter") {
            if (std::string(node.attribute("type").value()) == "area")
                failAt(src, node, "an area emitter must be nested in the <shape> that emits");
            const Child c = buildObject(src, node);
            if (c.emitter) scene_->emitters.push_back(c.emitter);
        } else if (tag == "alias") {
            const std::string id = requiredAttr(src, node, "id");
            const std::string as = requiredAttr(src, node, "as");
            const auto it = objects_.find(id);
            if (it == objects_.end()) failAt(src, node, "reference to undefined id '" + id + "'");
            registerId(src, node, as, it->second);
        } else if (isObjectTag(tag)) {
            buildObject(src, node);
            if (!node.attribute("id") && tag != "medium")
                logWarning(formatLocation(src.name, src.lineOf(node),
                                          nodeLabel(node) + ": top-level element without an id "
                                                            "is never used"));
        } else {
            failAt(src, node, "unexpected element in <scene>");
        }
    }

    void readInclude(const Source& src, const pugi::xml_node& node) {
        const std::string filename = requiredAttr(src, node, "filename");
        std::vector<std::string> candidates;
        if (fs::path(filename).is_absolute()) {
            candidates.push_back(filename);
        } else {
            candidates.push_back((fs::path(src.dir) / filename).lexically_normal().string());
            for (const std::string& dir : searchPaths_)
                candidates.push_back((fs::path(dir) / filename).lexically_normal().string());
        }
        std::string found, tried;
        std::error_code ec;
        for (const std::string& c : candidates) {
            if (fs::is_regular_file(c, ec)) {
                found = c;
                break;
            }
            tried += (tried.empty() ? "" : ", ") + c;
        }
        if (found.empty())
            failAt(src, node, "included file '" + filename + "' not found (tried: " + tried + ")");
        const std::string canonical = fs::weakly_canonical(found, ec).string();
        if (std::find(includeStack_.begin(), includeStack_.end(), canonical) != includeStack_.end())
            failAt(src, node, "recursive include of '" + found + "'");
        includeStack_.push_back(canonical);
        readDocument(loadSourceFile(found), /*isInclude=*/true);
        includeStack_.pop_back();
    }

    // --- parameters -------------------------------------------------------------------

    // Any numerical failure of a transform (a singular product, an overflow) becomes an
    // input error at the <transform> element rather than a bare exception.
    Transform readTransform(const Source& src, const pugi::xml_node& node) const {
        try {
            return readTransformSteps(src, node);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            failAt(src, node, std::string("invalid transform: ") + e.what());
        }
    }

    Transform readTransformSteps(const Source& src, const pugi::xml_node& node) const {
        Transform t;
        for (pugi::xml_node op = node.first_child(); op; op = op.next_sibling()) {
            if (op.type() != pugi::node_element) continue;
            const std::string tag = op.name();
            Transform step;
            if (tag == "translate") {
                step = Transform::translate(vectorAttrs(src, op, "value", 0.0f));
            } else if (tag == "scale") {
                Vec3 factors;
                if (op.attribute("value")) {
                    const std::vector<double> v = listAttr(src, op, "value", {1, 3});
                    factors = v.size() == 1 ? Vec3(float(v[0]))
                                            : Vec3(float(v[0]), float(v[1]), float(v[2]));
                } else {
                    factors = vectorAttrs(src, op, "value", 1.0f);
                }
                // A zero factor (also one that rounds to zero in float) flattens everything
                // it places and has no inverse.
                if (factors.x == 0 || factors.y == 0 || factors.z == 0)
                    failAt(src, op, "expected non-zero scale factors");
                try {
                    step = Transform::scale(factors);
                } catch (const std::exception&) {
                    failAt(src, op, "the scale is singular (factors too small to invert)");
                }
            } else if (tag == "rotate") {
                const Vec3 axis = vectorAttrs(src, op, "value", 0.0f);
                if (axis == Vec3(0.0f)) failAt(src, op, "expected a non-zero rotation axis");
                if (!op.attribute("angle")) failAt(src, op, "missing attribute 'angle'");
                step = Transform::rotate(axis, float(numberAttr(src, op, "angle", 0)));
            } else if (tag == "matrix") {
                const std::vector<double> v = listAttr(src, op, "value", {16, 9});
                Matrix4 m = Matrix4::identity();
                const int n = v.size() == 16 ? 4 : 3;
                for (int r = 0; r < n; ++r)
                    for (int c = 0; c < n; ++c) m.m[r][c] = v[size_t(r * n + c)];
                try {
                    step = Transform(m);
                } catch (const std::exception&) {
                    failAt(src, op, "the matrix is singular");
                }
            } else if (tag == "lookat" || tag == "lookAt") {
                const std::vector<double> o = listAttr(src, op, "origin", {3});
                const std::vector<double> g = listAttr(src, op, "target", {3});
                Vec3 up(0, 1, 0);
                if (op.attribute("up")) {
                    const std::vector<double> u = listAttr(src, op, "up", {3});
                    up = Vec3(float(u[0]), float(u[1]), float(u[2]));
                }
                const Vec3 origin{float(o[0]), float(o[1]), float(o[2])};
                const Vec3 target{float(g[0]), float(g[1]), float(g[2])};
                const Vec3 dir = target - origin;
                if (length(dir) == 0) failAt(src, op, "origin and target coincide");
                if (length(cross(normalize(up), normalize(dir))) < 1e-6f)
                    failAt(src, op, "the up vector is parallel to the viewing direction");
                step = Transform::lookAt(origin, target, up);
            } else {
                failAt(src, op,
                       "unknown transform operation (expected translate, rotate, scale, "
                       "matrix or lookat)");
            }
            // Each operation applies after the ones before it.
            t = step * t;
            // Points are placed in float: a product beyond the float range (two scales of
            // 1e20) would place them at infinity, and Embree aborts on such a ray.
            if (!withinFloatRange(t.matrix()) || !withinFloatRange(t.inverseMatrix()))
                failAt(src, op, "the transform so far has entries beyond the float range");
        }
        return t;
    }

    Rgb readColour(const Source& src, const pugi::xml_node& node, const std::string& name,
                   const std::string& text, bool srgb) const {
        const std::string trimmed(trimText(text));
        if (!trimmed.empty() && trimmed[0] == '#') {
            // #rrggbb is an sRGB-encoded 8-bit colour.
            unsigned value = 0;
            if (trimmed.size() != 7 || std::sscanf(trimmed.c_str() + 1, "%6x", &value) != 1)
                failAt(src, node,
                       "expected a colour '#rrggbb' in " + std::string(node.name()) + " '" + name +
                           "', got '" + text + "'");
            return {srgbToLinear(float((value >> 16) & 255) / 255.0f),
                    srgbToLinear(float((value >> 8) & 255) / 255.0f),
                    srgbToLinear(float(value & 255) / 255.0f)};
        }
        const auto list = parseNumberList(text);
        if (!list || (list->size() != 1 && list->size() != 3))
            failAt(src, node,
                   "expected 1 or 3 numbers in " + std::string(node.name()) + " '" + name +
                       "', got '" + text + "'");
        Rgb c = list->size() == 1 ? Rgb(float((*list)[0]))
                                  : Rgb(float((*list)[0]), float((*list)[1]), float((*list)[2]));
        if (srgb) c = Rgb(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
        return c;
    }

    Rgb readSpectrum(const Source& src, const pugi::xml_node& node, const std::string& name,
                     const std::string& text) const {
        if (text.find(':') == std::string::npos) {
            const auto list = parseNumberList(text);
            if (!list || list->size() != 1)
                failAt(src, node,
                       "expected a number or 'wavelength:value' pairs in spectrum '" + name +
                           "', got '" + text + "'");
            return Rgb(float((*list)[0]));
        }
        std::vector<std::pair<float, float>> samples;
        std::string entry;
        std::istringstream in(text);
        while (std::getline(in, entry, ',')) {
            const std::string e(trimText(entry));
            if (e.empty()) continue;
            const size_t colon = e.find(':');
            const auto wl =
                colon == std::string::npos ? std::nullopt : parseNumber(e.substr(0, colon));
            const auto v =
                colon == std::string::npos ? std::nullopt : parseNumber(e.substr(colon + 1));
            if (!wl || !v)
                failAt(src, node,
                       "expected 'wavelength:value' in spectrum '" + name + "', got '" + e + "'");
            if (!samples.empty() && *wl <= samples.back().first)
                failAt(src, node, "wavelengths in spectrum '" + name + "' must increase");
            samples.emplace_back(float(*wl), float(*v));
        }
        return sampledSpectrumToRgb(samples);
    }

    Param readParameter(const Source& src, const pugi::xml_node& node) const {
        Param p;
        p.tag = node.name();
        p.line = src.lineOf(node);
        p.name = attr(src, node, "name");
        if (p.name.empty()) failAt(src, node, "a parameter needs a 'name' attribute");
        if (p.tag == "transform") {
            p.kind = ParamKind::Transform;
            p.transform = readTransform(src, node);
            return p;
        }
        if (p.tag == "point" || p.tag == "vector") {
            p.kind = p.tag == "point" ? ParamKind::Point : ParamKind::Vector;
            p.vec = vectorAttrs(src, node, "value", 0.0f);
            p.text = node.attribute("value") ? attr(src, node, "value") : std::string();
            return p;
        }
        if (p.tag == "blackbody")
            failAt(src, node, "blackbody spectra are not supported; give an rgb value");
        if (p.tag == "spectrum" && node.attribute("filename"))
            failAt(src, node,
                   "spectrum files not supported ('" + attr(src, node, "filename") +
                       "'); give the spectrum inline as 'wavelength:value' pairs");
        if (!node.attribute("value")) failAt(src, node, "missing attribute 'value'");
        p.text = attr(src, node, "value");
        const std::string expected =
            "expected a number in " + p.tag + " '" + p.name + "', got '" + p.text + "'";
        if (p.tag == "float" || p.tag == "integer") {
            const auto v = parseNumber(p.text);
            if (!v) failAt(src, node, expected);
            if (p.tag == "integer" && *v != std::floor(*v))
                failAt(src, node,
                       "expected an integer in integer '" + p.name + "', got '" + p.text + "'");
            p.kind = p.tag == "float" ? ParamKind::Float : ParamKind::Integer;
            p.number = *v;
            p.rgb = Rgb(float(*v));
        } else if (p.tag == "boolean") {
            const auto b = parseBoolean(p.text);
            if (!b)
                failAt(src, node,
                       "expected true or false in boolean '" + p.name + "', got '" + p.text + "'");
            p.kind = ParamKind::Boolean;
            p.number = *b ? 1 : 0;
        } else if (p.tag == "string") {
            p.kind = ParamKind::String;
        } else if (p.tag == "rgb" || p.tag == "color" || p.tag == "srgb") {
            p.kind = ParamKind::Rgb;
            p.rgb = readColour(src, node, p.name, p.text, p.tag == "srgb");
        } else if (p.tag == "spectrum") {
            p.kind = ParamKind::Rgb;
            p.rgb = readSpectrum(src, node, p.name, p.text);
        }
        return p;
    }

    // --- elements ---------------------------------------------------------------------

    Properties makeProperties(const Source& src, const pugi::xml_node& node) const {
        Properties props(node.name(), attr(src, node, "type"), {src.name, src.lineOf(node)});
        props.setId(attr(src, node, "id"));
        auto& impl = props.impl();
        impl.sceneMajorVersion = majorVersion_;
        if (!src.dir.empty()) impl.searchPaths.push_back(src.dir);
        for (const std::string& dir : searchPaths_)
            if (std::find(impl.searchPaths.begin(), impl.searchPaths.end(), dir) ==
                impl.searchPaths.end())
                impl.searchPaths.push_back(dir);
        return props;
    }

    // Reads the parameters and builds the nested objects of `node` into `props`. Nested
    // settings elements (film, sampler, rfilter, integrator) are returned for the caller.
    std::vector<Properties> fillProperties(const Source& src, const pugi::xml_node& node,
                                           Properties& props) {
        // Elements are read recursively: bound the depth so that a deeply nested file
        // (thousands of mask or twosided levels) is an error, not a stack overflow.
        if (nesting_ >= kMaxNesting)
            failAt(src, node,
                   "objects nested more than " + std::to_string(kMaxNesting) +
                       " levels deep (a loop written out, or a generated file gone wrong?)");
        ++nesting_;
        struct LeaveLevel {
            int& level;
            ~LeaveLevel() { --level; }
        } leave{nesting_};
        const Properties* const outer = parent_;
        parent_ = &props;
        std::vector<Properties> settings;
        for (pugi::xml_node child = node.first_child(); child; child = child.next_sibling()) {
            if (child.type() != pugi::node_element) continue;
            const std::string tag = child.name();
            if (isParameterTag(tag)) {
                props.impl().addParam(readParameter(src, child));
            } else if (isObjectTag(tag)) {
                Child c = buildObject(src, child);
                c.name = attr(src, child, "name");
                props.impl().children.push_back(std::move(c));
            } else if (tag == "ref") {
                const std::string id = requiredAttr(src, child, "id");
                const auto it = objects_.find(id);
                if (it == objects_.end())
                    failAt(src, child, "reference to undefined id '" + id + "'");
                Child c = it->second;
                c.name = attr(src, child, "name");
                c.line = src.lineOf(child);
                c.used = false;
                props.impl().children.push_back(std::move(c));
            } else if (isSettingsTag(tag)) {
                Properties sub = makeProperties(src, child);
                std::vector<Properties> nested = fillProperties(src, child, sub);
                settings.push_back(std::move(sub));
                for (Properties& n : nested) settings.push_back(std::move(n));
            } else {
                failAt(src, child, "unexpected element here");
            }
        }
        parent_ = outer;
        return settings;
    }

    static void rejectSettings(const std::vector<Properties>& settings, const Properties& parent) {
        if (!settings.empty())
            settings.front().fail("unexpected inside " + describeElement(parent));
    }

    void registerId(const Source& src, const pugi::xml_node& node, const std::string& id,
                    const Child& c) {
        if (id.empty()) return;
        if (objects_.count(id)) failAt(src, node, "duplicate id '" + id + "'");
        objects_[id] = c;
    }

    // Runs a factory, turning stray non-input exceptions into located input errors.
    template <typename F>
    static auto callFactory(const Properties& props, F&& factory) {
        try {
            return factory();
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            props.fail(e.what());
        }
    }

    Child buildObject(const Source& src, const pugi::xml_node& node) {
        Properties props = makeProperties(src, node);
        if (props.pluginType().empty()) failAt(src, node, "missing attribute 'type'");
        rejectSettings(fillProperties(src, node, props), props);
        Child c;
        c.tag = node.name();
        c.id = props.id();
        c.line = src.lineOf(node);
        if (c.tag == "bsdf") {
            c.bsdf = callFactory(props, [&] { return createBsdf(props); });
        } else if (c.tag == "texture") {
            c.texture = callFactory(props, [&] { return createTexture(props); });
        } else if (c.tag == "emitter") {
            c.emitter = callFactory(props, [&] { return createEmitter(props); });
        } else if (c.tag == "medium") {
            c.medium = callFactory(props, [&] { return createMedium(props); });
            if (c.medium) {
                scene_->media.push_back(c.medium);
                declaredMedia_.push_back({c.medium.get(), src.name, c.line, c.id});
            }
        } else if (c.tag == "phase") {
            c.phase = callFactory(props, [&] { return createPhase(props); });
        } else if (c.tag == "volume") {
            c.volume = callFactory(props, [&] { return createVolume(props); });
        }
        props.warnUnused();
        registerId(src, node, props.id(), c);
        return c;
    }

    void readShape(const Source& src, const pugi::xml_node& node) {
        Properties props = makeProperties(src, node);
        if (props.pluginType().empty()) failAt(src, node, "missing attribute 'type'");
        rejectSettings(fillProperties(src, node, props), props);
        ShapeRef shape = callFactory(props, [&] { return createShape(props); });
        props.warnUnused();
        scene_->shapes.push_back(shape);
        if (shape->emitter) scene_->emitters.push_back(shape->emitter);
    }

    void readIntegratorElement(const Source& src, const pugi::xml_node& node) {
        if (sawIntegrator_) failAt(src, node, "the scene has more than one <integrator>");
        sawIntegrator_ = true;
        Properties props = makeProperties(src, node);
        std::vector<Properties> nested = fillProperties(src, node, props);
        // Unwrap wrappers such as Mitsuba 3's `moment` down to the integrator they hold.
        while (isIntegratorWrapper(props.pluginType())) {
            if (nested.empty() || nested.front().tag() != "integrator")
                props.fail("expected a nested <integrator> inside this wrapper");
            props.warn("integrator wrapper '" + props.pluginType() +
                       "' is ignored; rendering its nested integrator '" +
                       nested.front().pluginType() + "'");
            props.warnUnused();
            Properties inner = std::move(nested.front());
            std::vector<Properties> rest(std::make_move_iterator(nested.begin() + 1),
                                         std::make_move_iterator(nested.end()));
            props = std::move(inner);
            nested = std::move(rest);
        }
        rejectSettings(nested, props);
        readIntegrator(props, scene_->integrator);
        props.warnUnused();
    }

    void readSensorElement(const Source& src, const pugi::xml_node& node) {
        if (sawSensor_) failAt(src, node, "the scene has more than one <sensor>");
        sawSensor_ = true;
        Properties props = makeProperties(src, node);
        std::vector<Properties> nested = fillProperties(src, node, props);
        readSensor(props, scene_->cameraDesc);
        // Mitsuba 0.5 scenes reference the camera's medium unnamed, 3.x ones as "medium".
        scene_->cameraMedium = props.getMedium("");
        if (!scene_->cameraMedium) scene_->cameraMedium = props.getMedium("medium");
        props.warnUnused();
        for (const Properties& sub : nested) {
            if (sub.tag() == "film") {
                readFilm(sub, scene_->film);
                sub.warnUnused();
            } else if (sub.tag() == "rfilter") {
                readReconstructionFilter(sub, scene_->film);
                sub.warnUnused();
            } else if (sub.tag() == "sampler") {
                readSampler(sub, scene_->sampler);
                sub.warnUnused();
            } else {
                sub.fail("unexpected inside " + describeElement(props));
            }
        }
    }

public:
    static Source loadSourceFile(const std::string& path) {
        // Devices and pipes (/dev/zero, a FIFO) would be read forever; folders not at all.
        std::error_code fileError;
        if (fs::exists(path, fileError) && !fs::is_regular_file(path, fileError))
            throw InputError(formatLocation(
                path, 0,
                fs::is_directory(path, fileError)
                    ? "is a folder, expected a scene file"
                    : "is not a regular file (a device or pipe?), expected a scene file"));
        std::ifstream in(path, std::ios::binary);
        if (!in) throw InputError(formatLocation(path, 0, "cannot open the scene file"));
        std::ostringstream text;
        text << in.rdbuf();
        std::error_code ec;
        const fs::path p = fs::absolute(path, ec);
        const std::string dir = p.parent_path().lexically_normal().string();
        return Source(path, dir, text.str());
    }
};

}  // namespace

std::unique_ptr<Scene> loadScene(const std::string& path, const LoadOptions& options) {
    SceneReader reader(options);
    return reader.read(SceneReader::loadSourceFile(path));
}

std::unique_ptr<Scene> loadSceneFromString(const std::string& xml, const std::string& baseDir,
                                           const LoadOptions& options,
                                           const std::string& virtualName) {
    SceneReader reader(options);
    return reader.read(Source(virtualName, baseDir, xml));
}

}  // namespace ears
