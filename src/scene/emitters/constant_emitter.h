// Mitsuba's `constant` environment: the same radiance L from every direction at infinity.
#pragma once

#include "scene/emitter.h"

namespace ears {

class ConstantEmitter final : public Emitter {
public:
    explicit ConstantEmitter(const Rgb& radiance) : radiance_(radiance) {}

    void preprocess(const Vec3& sceneCenter, float sceneRadius) override;
    // Directions uniform over the sphere (pdf 1 / 4pi): the light has no preferred
    // direction, and the BSDF's cosine is handled by MIS with BSDF sampling.
    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    Rgb radianceEscaped(const Vec3& d) const override {
        (void)d;
        return radiance_;
    }
    float pdfEscaped(const Vec3& ref, const Vec3& d) const override;

    bool isInfinite() const override { return true; }
    // Flux entering the scene's bounding sphere: L * pi * (4 pi r^2).
    float power() const override;

private:
    Rgb radiance_;
    Vec3 sceneCenter_{0.0f};
    float sceneRadius_ = 1.0f;
};

}  // namespace ears
