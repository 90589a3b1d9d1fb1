// Mitsuba's `point` light: an isotropic point source of radiant intensity I [W/sr].
#pragma once

#include "scene/emitter.h"

namespace ears {

class PointEmitter final : public Emitter {
public:
    PointEmitter(const Vec3& position, const Rgb& intensity)
        : position_(position), intensity_(intensity) {}

    // Always the point itself; radiance field I / r^2, pdf 1 (delta).
    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    bool isDelta() const override { return true; }
    float power() const override { return 4.0f * kPi * intensity_.average(); }

    const Vec3& position() const { return position_; }

private:
    Vec3 position_;
    Rgb intensity_;
};

}  // namespace ears
