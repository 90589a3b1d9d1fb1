// Thin dielectric slab (Mitsuba's `thindielectric`): two parallel interfaces so close that
// the transmitted ray leaves undeflected (wi = -wo) and the reflectance sums all internal
// bounces, R' = R + T^2 R / (1 - R^2) = 2R / (1 + R). Two-sided; no radiance scaling since
// the path ends up in the medium it came from.
//
// As in Mitsuba 3, the transmission is a null (pass-through) lobe, not a scattering event:
// a volumetric integrator does not count it as a bounce and lets shadow rays through with
// the weight nullTransmission() = (1 - R') * specular_transmittance. This is what makes a
// thin-dielectric shell around a medium behave like Mitsuba's index-matched boundary.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class ThinDielectricBsdf final : public Bsdf {
public:
    ThinDielectricBsdf(float eta, TextureRef specularReflectance, TextureRef specularTransmittance);

    Rgb eval(const BsdfQuery&, const Vec3&, const Vec3&) const override { return {}; }
    float pdf(const BsdfQuery&, const Vec3&, const Vec3&) const override { return 0.0f; }
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override {
        return kLobeDelta | kLobeReflection | kLobeTransmission | kLobeNull;
    }
    Rgb albedo(const BsdfQuery& q) const override;
    Rgb nullTransmission(const BsdfQuery& q, const Vec3& wo) const override;

    // Total reflectance of the slab for |cos theta|.
    float slabReflectance(float cosTheta) const;

private:
    float eta_;
    TextureRef specularReflectance_, specularTransmittance_;
};

}  // namespace ears
