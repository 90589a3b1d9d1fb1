// Rough plastic (Mitsuba 3's `roughplastic`): a microfacet specular reflection off a rough
// dielectric coating plus the plastic diffuse substrate term, where the smooth Fresnel
// transmittances of `plastic` are replaced by the rough coating's directional
// transmittance T(cos) and the internal reflectance by its cosine-weighted hemispherical
// average for 1/eta. Like Mitsuba, both are tabulated once per material (64 cosines) by
// quadrature over visible normals, and T is linearly interpolated. Isotropic; one-sided.
#pragma once

#include <array>

#include "scene/bsdf.h"
#include "scene/bsdfs/microfacet.h"
#include "scene/texture.h"

namespace ears {

class RoughPlasticBsdf final : public Bsdf {
public:
    static constexpr int kTableSize = 64;

    // eta = interior IOR / exterior IOR.
    RoughPlasticBsdf(float eta, const MicrofacetDistribution& distribution,
                     TextureRef diffuseReflectance, TextureRef specularReflectance, bool nonlinear);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeGlossy | kLobeDiffuse | kLobeReflection; }
    Rgb albedo(const BsdfQuery& q) const override;

    // The coating's tabulated transmittance for cos(theta) in [0, 1] and its internal
    // diffuse reflectance (exposed for tests).
    float externalTransmittance(float cosTheta) const;
    float internalReflectance() const { return internalReflectance_; }

private:
    float specularProbability(float cosWo) const;

    float eta_, invEta2_;
    MicrofacetDistribution distr_;
    TextureRef diffuseReflectance_, specularReflectance_;
    bool nonlinear_;
    float specularSamplingWeight_;
    std::array<float, kTableSize> transmittance_{};
    float internalReflectance_ = 0;
};

}  // namespace ears
