// Rough dielectric interface (Mitsuba's `roughdielectric`): microfacet reflection and
// refraction after Walter et al. 2007, "Microfacet Models for Refraction through Rough
// Surfaces", with Smith shadowing-masking. Two-sided; wo below the surface means inside.
// Reflection vs refraction is chosen by the Fresnel term at the sampled microfacet.
#pragma once

#include "scene/bsdf.h"
#include "scene/bsdfs/microfacet.h"
#include "scene/texture.h"

namespace ears {

class RoughDielectricBsdf final : public Bsdf {
public:
    // eta = interior IOR / exterior IOR.
    RoughDielectricBsdf(float eta, const MicrofacetDistribution& distribution,
                        TextureRef specularReflectance, TextureRef specularTransmittance);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    bool isAnisotropic() const override { return !distr_.isIsotropic(); }
    uint32_t lobes() const override { return kLobeGlossy | kLobeReflection | kLobeTransmission; }
    Rgb albedo(const BsdfQuery& q) const override;

private:
    // The generalized half-vector of (wo, wi), oriented to the upper hemisphere; false if
    // the configuration cannot be produced by any microfacet seen from both sides.
    bool halfVector(const Vec3& wo, const Vec3& wi, Vec3* m) const;

    float eta_;
    MicrofacetDistribution distr_;
    TextureRef specularReflectance_, specularTransmittance_;
};

}  // namespace ears
