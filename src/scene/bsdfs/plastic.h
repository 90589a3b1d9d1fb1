// Smooth plastic (Mitsuba 3's `plastic`): a diffuse substrate under a smooth dielectric
// coating. A delta specular reflection off the coating (Fresnel-weighted) plus a diffuse
// lobe for light that enters, scatters in the substrate and leaves again:
//   f cos = R / (1 - Fdr_int) * (1 - F(cos_o)) (1 - F(cos_i)) / eta^2 * cos_i / pi
// where 1 / (1 - Fdr_int) sums the internal reflections at the coating (with R inside the
// denominator too when `nonlinear`). One-sided.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class PlasticBsdf final : public Bsdf {
public:
    // eta = interior IOR / exterior IOR.
    PlasticBsdf(float eta, TextureRef diffuseReflectance, TextureRef specularReflectance,
                bool nonlinear);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeDelta | kLobeDiffuse | kLobeReflection; }
    Rgb albedo(const BsdfQuery& q) const override;

    // Probability that sample() picks the specular lobe for wo (cos(wo) > 0).
    float specularProbability(float cosWo) const;

private:
    Rgb diffuseTerm(const BsdfQuery& q, float cosWo, float cosWi) const;

    float eta_, invEta2_;
    float fdrInt_;
    float specularSamplingWeight_;
    TextureRef diffuseReflectance_, specularReflectance_;
    bool nonlinear_;
};

}  // namespace ears
