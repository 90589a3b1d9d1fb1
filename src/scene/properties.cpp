#include "scene/properties.h"
#include <algorithm>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "scene/loader/properties_impl.h"
#include "scene/loader/value_text.h"

namespace ears {

namespace {

bool nameMatches(Names names, std::string_view name) {
    for (std::string_view n : names)
        if (n == name) return true;
    return false;
}

std::string firstName(Names names) {
    return names.size() > 0 ? std::string(*names.begin()) : std::string();
}

std::string kindLabel(const Param& p) { return p.tag.empty() ? std::string("value") : p.tag; }

}  // namespace

// --- Impl -------------------------------------------------------------------------------

const Param* Properties::Impl::find(Names names) const {
    for (std::string_view n : names)
        for (const Param& p : params)
            if (p.name == n) {
                if (n != *names.begin()) spelledAs[std::string(*names.begin())] = p.name;
                return &p;
            }
    return nullptr;
}

Param* Properties::Impl::find(Names names) {
    return const_cast<Param*>(static_cast<const Impl*>(this)->find(names));
}

void Properties::Impl::addParam(Param param) {
    for (Param& p : params) {
        if (p.name == param.name) {
            p = std::move(param);
            return;
        }
    }
    params.push_back(std::move(param));
}

const Child* Properties::Impl::findChild(std::string_view tag, std::string_view name) const {
    for (const Child& c : children)
        if (c.tag == tag && c.name == name) return &c;
    return nullptr;
}

// --- Properties -------------------------------------------------------------------------

Properties::Properties(std::string tag, std::string pluginType, Location where)
    : tag_(std::move(tag)),
      type_(std::move(pluginType)),
      where_(std::move(where)),
      impl_(std::make_unique<Impl>()) {}
Properties::~Properties() = default;
Properties::Properties(Properties&&) noexcept = default;
Properties& Properties::operator=(Properties&&) noexcept = default;

bool Properties::has(Names names) const {
    if (impl_->find(names)) return true;
    for (const Child& c : impl_->children)
        if (!c.name.empty() && nameMatches(names, c.name)) return true;
    return false;
}

namespace {
// The element as written in the file, e.g. <bsdf type="diffuse" id="white">.
std::string elementLabel(const std::string& tag, const std::string& type, const std::string& id) {
    std::string s = "<" + tag;
    if (!type.empty()) s += " type=\"" + type + "\"";
    if (!id.empty()) s += " id=\"" + id + "\"";
    return s + ">";
}
}  // namespace

std::string describeElement(const Properties& props) {
    return elementLabel(props.tag(), props.pluginType(), props.id());
}

void Properties::fail(const std::string& message) const {
    throw InputError(
        formatLocation(where_.file, where_.line, elementLabel(tag_, type_, id_) + ": " + message));
}

void Properties::failParam(std::string_view canonical, const std::string& message) const {
    std::string_view name = canonical;
    const bool written = std::any_of(impl_->params.begin(), impl_->params.end(),
                                     [&](const Param& p) { return p.name == canonical; });
    if (const auto alias = impl_->spelledAs.find(canonical);
        !written && alias != impl_->spelledAs.end())
        name = alias->second;
    int line = where_.line;
    for (const Param& p : impl_->params)
        if (p.name == name) line = p.line;
    throw InputError(formatLocation(
        where_.file, line,
        elementLabel(tag_, type_, id_) + ": parameter '" + std::string(name) + "': " + message));
}

void Properties::warn(const std::string& message) const {
    logWarning(
        formatLocation(where_.file, where_.line, elementLabel(tag_, type_, id_) + ": " + message));
}

void Properties::warnUnused() const {
    for (const Param& p : impl_->params) {
        if (p.used) continue;
        p.used = true;  // once
        logWarning(formatLocation(where_.file, p.line,
                                  elementLabel(tag_, type_, id_) + ": unused parameter '" + p.name +
                                      "' (" + kindLabel(p) + ")"));
    }
    for (const Child& c : impl_->children) {
        if (c.used) continue;
        c.used = true;
        std::string what = "<" + c.tag;
        if (!c.name.empty()) what += " name=\"" + c.name + "\"";
        if (!c.id.empty()) what += " id=\"" + c.id + "\"";
        logWarning(formatLocation(
            where_.file, c.line, elementLabel(tag_, type_, id_) + ": unused nested " + what + ">"));
    }
}

float Properties::getFloat(Names names, float def) const {
    const Param* p = impl_->find(names);
    if (!p) return def;
    p->used = true;
    switch (p->kind) {
        case ParamKind::Float:
        case ParamKind::Integer:
        case ParamKind::Boolean:
            return float(p->number);
        case ParamKind::Rgb:
            if (p->rgb.r == p->rgb.g && p->rgb.g == p->rgb.b) return p->rgb.r;
            failParam(p->name, "expected a single number, got the colour '" + p->text + "'");
        case ParamKind::String: {
            const auto v = parseNumber(p->text);
            if (!v) failParam(p->name, "expected a number, got '" + p->text + "'");
            return float(*v);
        }
        default:
            failParam(p->name, "expected a number, got a " + kindLabel(*p));
    }
}

float Properties::getFloat(Names names) const {
    if (!impl_->find(names)) fail("missing required float parameter '" + firstName(names) + "'");
    return getFloat(names, 0.0f);
}

int Properties::getInt(Names names, int def) const {
    const Param* p = impl_->find(names);
    if (!p) return def;
    p->used = true;
    double v = 0;
    switch (p->kind) {
        case ParamKind::Float:
        case ParamKind::Integer:
        case ParamKind::Boolean:
            v = p->number;
            break;
        case ParamKind::String: {
            const auto parsed = parseNumber(p->text);
            if (!parsed) failParam(p->name, "expected an integer, got '" + p->text + "'");
            v = *parsed;
            break;
        }
        default:
            failParam(p->name, "expected an integer, got a " + kindLabel(*p));
    }
    if (v != std::floor(v)) failParam(p->name, "expected an integer, got '" + p->text + "'");
    if (std::fabs(v) > 2147483647.0)
        failParam(
            p->name,
            "expected an integer from -2147483647 to 2147483647 (too large for an integer), got '" +
                p->text + "'");
    return int(v);
}

bool Properties::getBool(Names names, bool def) const {
    const Param* p = impl_->find(names);
    if (!p) return def;
    p->used = true;
    if (p->kind == ParamKind::Boolean || p->kind == ParamKind::Integer) return p->number != 0;
    const auto b = parseBoolean(p->text);
    if (!b) failParam(p->name, "expected true or false, got '" + p->text + "'");
    return *b;
}

std::string Properties::getString(Names names, const std::string& def) const {
    const Param* p = impl_->find(names);
    if (!p) return def;
    p->used = true;
    return p->text;
}

std::string Properties::getString(Names names) const {
    if (!impl_->find(names)) fail("missing required string parameter '" + firstName(names) + "'");
    return getString(names, std::string());
}

namespace {
Vec3 vectorValue(const Properties& props, const Param* p) {
    p->used = true;
    if (p->kind == ParamKind::Point || p->kind == ParamKind::Vector) return p->vec;
    if (p->kind == ParamKind::String || p->kind == ParamKind::Rgb) {
        const auto list = parseNumberList(p->text);
        if (list && list->size() == 3)
            return Vec3(float((*list)[0]), float((*list)[1]), float((*list)[2]));
    }
    props.failParam(p->name, "expected a point or vector (x, y, z), got '" + p->text + "'");
}
}  // namespace

Vec3 Properties::getPoint(Names names, Vec3 def) const {
    const Param* p = impl_->find(names);
    return p ? vectorValue(*this, p) : def;
}

Vec3 Properties::getVector(Names names, Vec3 def) const {
    const Param* p = impl_->find(names);
    return p ? vectorValue(*this, p) : def;
}

Transform Properties::getTransform(Names names, const Transform& def) const {
    const Param* p = impl_->find(names);
    if (!p) return def;
    p->used = true;
    if (p->kind != ParamKind::Transform)
        failParam(p->name, "expected a <transform>, got a " + kindLabel(*p));
    return p->transform;
}

Rgb Properties::getRgb(Names names, Rgb def) const {
    const Param* p = impl_->find(names);
    if (!p) {
        // A constant texture given where a colour is expected is still a colour.
        for (const Child& c : impl_->children) {
            if (c.tag == "texture" && nameMatches(names, c.name)) {
                c.used = true;
                if (!c.texture->isConstant())
                    fail("parameter '" + c.name + "' must be a colour, not a texture");
                return c.texture->mean();
            }
        }
        return def;
    }
    p->used = true;
    switch (p->kind) {
        case ParamKind::Rgb:
        case ParamKind::Float:
        case ParamKind::Integer:
            return p->rgb;
        case ParamKind::String: {
            const auto list = parseNumberList(p->text);
            if (list && list->size() == 1) return Rgb(float((*list)[0]));
            if (list && list->size() == 3)
                return Rgb(float((*list)[0]), float((*list)[1]), float((*list)[2]));
            failParam(p->name, "expected a colour, got '" + p->text + "'");
        }
        default:
            failParam(p->name,
                      "expected a colour (rgb, spectrum or float), got a " + kindLabel(*p));
    }
}

Rgb Properties::getRgb(Names names) const {
    if (!has(names)) fail("missing required colour parameter '" + firstName(names) + "'");
    return getRgb(names, Rgb());
}

TextureRef Properties::getTexture(Names names, Rgb def) const {
    for (std::string_view n : names) {
        for (const Child& c : impl_->children) {
            if (c.tag == "texture" && c.name == n) {
                c.used = true;
                return c.texture;
            }
        }
    }
    if (impl_->find(names)) return std::make_shared<ConstantTexture>(getRgb(names, def));
    return std::make_shared<ConstantTexture>(def);
}

TextureRef Properties::getTexture(Names names) const {
    if (!has(names)) fail("missing required texture or colour '" + firstName(names) + "'");
    return getTexture(names, Rgb());
}

std::shared_ptr<const Bsdf> Properties::getBsdf() const {
    for (const Child& c : impl_->children) {
        if (c.tag == "bsdf") {
            c.used = true;
            return c.bsdf;
        }
    }
    return nullptr;
}

std::vector<std::shared_ptr<const Bsdf>> Properties::getBsdfs() const {
    std::vector<std::shared_ptr<const Bsdf>> out;
    for (const Child& c : impl_->children) {
        if (c.tag == "bsdf") {
            c.used = true;
            out.push_back(c.bsdf);
        }
    }
    return out;
}

std::shared_ptr<Emitter> Properties::getEmitter() const {
    for (const Child& c : impl_->children) {
        if (c.tag == "emitter") {
            c.used = true;
            return c.emitter;
        }
    }
    return nullptr;
}

const Medium* Properties::getMedium(std::string_view name) const {
    for (const Child& c : impl_->children) {
        if (c.tag == "medium" && c.name == name) {
            c.used = true;
            return c.medium.get();
        }
    }
    // A named reference to something else in a medium slot is a mistake, not an absence.
    if (!name.empty())
        for (const Child& c : impl_->children)
            if (c.name == name && c.tag != "medium") {
                // Built by appending (GCC 12 warns falsely on "'" + std::string chains).
                std::string message = "'";
                message.append(name).append("' must be a <medium>, but ");
                message.append(c.id.empty() ? std::string("the nested object") : "'" + c.id + "'");
                message.append(" is a <").append(c.tag).append(">");
                fail(message);
            }
    return nullptr;
}

std::shared_ptr<const PhaseFunction> Properties::getPhase() const {
    for (const Child& c : impl_->children) {
        if (c.tag == "phase") {
            c.used = true;
            return c.phase;
        }
    }
    return nullptr;
}

std::vector<std::shared_ptr<const PhaseFunction>> Properties::getPhases() const {
    std::vector<const Child*> phases;
    for (const Child& c : impl_->children) {
        if (c.tag == "phase") {
            c.used = true;
            phases.push_back(&c);
        }
    }
    std::stable_sort(phases.begin(), phases.end(),
                     [](const Child* a, const Child* b) { return a->name < b->name; });
    std::vector<std::shared_ptr<const PhaseFunction>> out;
    for (const Child* c : phases) out.push_back(c->phase);
    return out;
}

std::shared_ptr<const VolumeGrid> Properties::getVolume(Names names) const {
    for (std::string_view n : names) {
        for (const Child& c : impl_->children) {
            if (c.tag == "volume" && c.name == n) {
                c.used = true;
                return c.volume;
            }
        }
    }
    return nullptr;
}

std::string Properties::resolvePath(const std::string& filename) const {
    namespace fs = std::filesystem;
    const fs::path name(filename);
    std::string tried;
    // The first candidate that exists but is not a regular file (a folder, a device, a
    // pipe): said so, rather than "not found", when no candidate is a regular file.
    std::string notAFile;
    const auto accept = [&](const fs::path& candidate) {
        std::error_code ec;
        const fs::file_status status = fs::status(candidate, ec);
        if (ec || !fs::exists(status)) return false;
        if (fs::is_regular_file(status)) return true;
        if (notAFile.empty())
            notAFile = candidate.string() +
                       (fs::is_directory(status) ? " is a folder" : " is not a regular file");
        return false;
    };
    if (name.is_absolute()) {
        if (accept(name)) return name.lexically_normal().string();
        tried = name.string();
    } else {
        for (const std::string& dir : impl_->searchPaths) {
            const fs::path candidate = (fs::path(dir) / name).lexically_normal();
            if (accept(candidate)) return candidate.string();
            if (!tried.empty()) tried += ", ";
            tried += candidate.string();
        }
        if (impl_->searchPaths.empty()) {
            if (accept(name)) return name.string();
            tried = name.string();
        }
    }
    if (!notAFile.empty()) fail("file '" + filename + "': " + notAFile + ", expected a file");
    fail("file '" + filename + "' not found (tried: " + tried + ")");
}

}  // namespace ears
