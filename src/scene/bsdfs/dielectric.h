// Smooth dielectric interface (Mitsuba's `dielectric`): delta reflection and delta
// refraction, chosen in proportion to the Fresnel reflectance. Two-sided by nature: wo
// below the surface means the path is inside the interior medium.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class DielectricBsdf final : public Bsdf {
public:
    // eta = interior IOR / exterior IOR.
    DielectricBsdf(float eta, TextureRef specularReflectance, TextureRef specularTransmittance);

    Rgb eval(const BsdfQuery&, const Vec3&, const Vec3&) const override { return {}; }
    float pdf(const BsdfQuery&, const Vec3&, const Vec3&) const override { return 0.0f; }
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeDelta | kLobeReflection | kLobeTransmission; }
    Rgb albedo(const BsdfQuery& q) const override;

    float eta() const { return eta_; }

private:
    float eta_;
    TextureRef specularReflectance_, specularTransmittance_;
};

}  // namespace ears
