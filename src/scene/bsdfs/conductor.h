// Smooth conductor (Mitsuba's `conductor`): a delta mirror weighted by the exact conductor
// Fresnel reflectance of the complex IOR eta + i k. eta = 0, k = 1 gives reflectance 1
// (Mitsuba's material "none"). One-sided: black from below.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class ConductorBsdf final : public Bsdf {
public:
    ConductorBsdf(Rgb eta, Rgb k, TextureRef specularReflectance);

    Rgb eval(const BsdfQuery&, const Vec3&, const Vec3&) const override { return {}; }
    float pdf(const BsdfQuery&, const Vec3&, const Vec3&) const override { return 0.0f; }
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeDelta | kLobeReflection; }
    Rgb albedo(const BsdfQuery& q) const override;

private:
    Rgb eta_, k_;
    TextureRef specularReflectance_;
};

}  // namespace ears
