// createTexture: the texture plugins by scene-file type.
#include <algorithm>

#include "core/error.h"
#include "core/image.h"
#include "scene/factories.h"
#include "scene/textures/bitmap_texture.h"
#include "scene/textures/checkerboard_texture.h"

namespace ears {

namespace {

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

// Mitsuba 0.5 scales and offsets uvs with uscale/vscale/uoffset/voffset; Mitsuba 3 has
// a `to_uv` transform. Both become one transform applied to (u, v, 0).
Transform textureTransform(const Properties& props) {
    Transform t = props.getTransform({"to_uv", "toUV"});
    const float uscale = props.getFloat({"uscale"}, 1.0f),
                vscale = props.getFloat({"vscale"}, 1.0f);
    const float uoffset = props.getFloat({"uoffset"}, 0.0f),
                voffset = props.getFloat({"voffset"}, 0.0f);
    if (uscale != 1 || vscale != 1 || uoffset != 0 || voffset != 0)
        t = Transform::translate(Vec3(uoffset, voffset, 0)) *
            Transform::scale(Vec3(uscale, vscale, 1)) * t;
    return t;
}

TextureRef createBitmap(const Properties& props) {
    const std::string filename = props.getString({"filename"});
    const std::string path = props.resolvePath(filename);
    const bool raw = props.getBool({"raw"}, false);
    const std::string filterName = props.getString({"filter_type", "filterType"}, "bilinear");
    TextureFilter filter = TextureFilter::Bilinear;
    if (filterName == "nearest")
        filter = TextureFilter::Nearest;
    else if (filterName == "bilinear" || filterName == "ewa" || filterName == "trilinear")
        filter = TextureFilter::Bilinear;
    else
        props.failParam("filter_type", "expected nearest or bilinear, got '" + filterName + "'");
    std::string wrapName = props.getString({"wrap_mode", "wrapMode"}, "repeat");
    // Mitsuba 0.5 sets the two axes separately; one mode for both is supported.
    wrapName = props.getString({"wrapModeU"}, wrapName);
    const std::string wrapV = props.getString({"wrapModeV"}, wrapName);
    if (wrapV != wrapName) props.warn("different u and v wrap modes; '" + wrapName + "' is used");
    TextureWrap wrap = TextureWrap::Repeat;
    if (wrapName == "repeat")
        wrap = TextureWrap::Repeat;
    else if (wrapName == "mirror")
        wrap = TextureWrap::Mirror;
    else if (wrapName == "clamp")
        wrap = TextureWrap::Clamp;
    else
        props.failParam("wrap_mode", "expected repeat, mirror or clamp, got '" + wrapName + "'");
    // 8-bit images are sRGB-encoded unless `raw`; EXR data is linear anyway.
    const float gamma = props.getFloat({"gamma"}, 0.0f);
    if (gamma != 0 && gamma != -1 && gamma != 2.2f && gamma != 1.0f)
        props.warn("gamma " + std::to_string(gamma) + " is treated as sRGB");
    Image image;
    try {
        image = readImage(path, raw || gamma == 1.0f);
    } catch (const std::exception& e) {
        props.fail(std::string("cannot read texture: ") + e.what());
    }
    if (image.empty()) props.fail("texture image '" + path + "' is empty");
    if (const size_t repaired = repairTexels(image))
        props.warn("texture '" + path + "': " + std::to_string(repaired) +
                   " texel values were NaN, infinite or negative and were set to 0");
    return std::make_shared<BitmapTexture>(std::move(image), filter, wrap, textureTransform(props));
}

TextureRef createCheckerboard(const Properties& props) {
    const Rgb c0 = props.getRgb({"color0"}, Rgb(0.4f));
    const Rgb c1 = props.getRgb({"color1"}, Rgb(0.2f));
    return std::make_shared<CheckerboardTexture>(c0, c1, textureTransform(props));
}

}  // namespace

const std::vector<std::string>& knownTextureTypes() {
    static const std::vector<std::string> types = {"bitmap", "checkerboard"};
    return types;
}

TextureRef createTexture(const Properties& props) {
    const std::string& type = props.pluginType();
    if (type == "bitmap") return createBitmap(props);
    if (type == "checkerboard") return createCheckerboard(props);
    props.fail("unknown texture type '" + type + "' (known: " + joined(knownTextureTypes()) + ")");
}

}  // namespace ears
