#include "scene/textures/checkerboard_texture.h"

#include <cmath>

namespace ears {

Rgb CheckerboardTexture::eval(Vec2 uvIn) const {
    const Vec3 p = toUv_.applyPoint(Vec3(uvIn.x, uvIn.y, 0));
    const bool upperU = p.x - std::floor(p.x) > 0.5f;
    const bool upperV = p.y - std::floor(p.y) > 0.5f;
    return upperU == upperV ? color0_ : color1_;
}

}  // namespace ears
