// Mitsuba's `checkerboard` texture: two colours alternating on the unit uv square split
// into four quarters (color0 where u and v fall into the same half, color1 elsewhere).
#pragma once

#include "core/transform.h"
#include "scene/texture.h"

namespace ears {

class CheckerboardTexture final : public Texture {
public:
    CheckerboardTexture(Rgb color0, Rgb color1, const Transform& toUv)
        : color0_(color0), color1_(color1), toUv_(toUv) {}

    Rgb eval(Vec2 uv) const override;
    Rgb mean() const override { return (color0_ + color1_) * 0.5f; }

private:
    Rgb color0_, color1_;
    Transform toUv_;
};

}  // namespace ears
