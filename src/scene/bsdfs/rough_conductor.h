// Rough conductor (Mitsuba's `roughconductor`): Cook-Torrance microfacet reflection with the
// exact conductor Fresnel term, Beckmann or GGX, anisotropic. One-sided.
#pragma once

#include "scene/bsdf.h"
#include "scene/bsdfs/microfacet.h"
#include "scene/texture.h"

namespace ears {

class RoughConductorBsdf final : public Bsdf {
public:
    RoughConductorBsdf(Rgb eta, Rgb k, const MicrofacetDistribution& distribution,
                       TextureRef specularReflectance);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    bool isAnisotropic() const override { return !distr_.isIsotropic(); }
    uint32_t lobes() const override { return kLobeGlossy | kLobeReflection; }
    Rgb albedo(const BsdfQuery& q) const override;

private:
    Rgb eta_, k_;
    MicrofacetDistribution distr_;
    TextureRef specularReflectance_;
};

}  // namespace ears
