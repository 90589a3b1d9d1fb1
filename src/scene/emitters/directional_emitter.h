// Mitsuba's `directional` light: parallel light of irradiance E [W/m^2] travelling along
// `direction` (or +z of `to_world`), i.e. a delta distribution in direction.
#pragma once

#include "scene/emitter.h"

namespace ears {

class DirectionalEmitter final : public Emitter {
public:
    // `direction` is the direction the light travels in (need not be normalized).
    DirectionalEmitter(const Vec3& direction, const Rgb& irradiance);

    void preprocess(const Vec3& sceneCenter, float sceneRadius) override;
    // wi = -direction, dist = infinity, radiance = E (the delta's weight), pdf 1.
    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    bool isDelta() const override { return true; }
    // Power through the disk that the scene's bounding sphere presents to the light.
    float power() const override { return irradiance_.average() * kPi * sqr(sceneRadius_); }

    const Vec3& direction() const { return direction_; }

private:
    Vec3 direction_;
    Rgb irradiance_;
    Vec3 sceneCenter_{0.0f};
    float sceneRadius_ = 1.0f;
};

}  // namespace ears
