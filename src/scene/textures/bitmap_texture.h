// Mitsuba's `bitmap` texture: an image looked up by uv, with uv (0,0) at the image's
// top-left corner (as in Mitsuba; OBJ loading flips v), bilinear or nearest filtering and a wrap
// mode.
#pragma once

#include "core/image.h"
#include "core/transform.h"
#include "scene/texture.h"

namespace ears {

enum class TextureFilter { Nearest, Bilinear };
enum class TextureWrap { Repeat, Mirror, Clamp };

class BitmapTexture final : public Texture {
public:
    // `toUv` maps the surface uv (as the point (u, v, 0)) to texture space.
    BitmapTexture(Image image, TextureFilter filter, TextureWrap wrap, const Transform& toUv);

    Rgb eval(Vec2 uv) const override;
    Rgb mean() const override { return mean_; }

private:
    Rgb texel(int x, int y) const;  // with wrapping applied

    Image image_;
    TextureFilter filter_;
    TextureWrap wrap_;
    Transform toUv_;
    bool identityUv_;
    Rgb mean_;
};

}  // namespace ears
