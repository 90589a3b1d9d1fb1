#include "scene/bsdfs/rough_conductor.h"

#include <cmath>
#include <utility>

#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

RoughConductorBsdf::RoughConductorBsdf(Rgb eta, Rgb k, const MicrofacetDistribution& distribution,
                                       TextureRef specularReflectance)
    : eta_(eta),
      k_(k),
      distr_(distribution),
      specularReflectance_(std::move(specularReflectance)) {}

Rgb RoughConductorBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return {};
    const Vec3 m = normalize(wo + wi);
    const float D = distr_.D(m);
    if (D == 0) return {};
    const float G = distr_.G(wo, wi, m);
    const float value = D * G / (4.0f * wo.z);
    if (!std::isfinite(value)) return {};
    return specularReflectance_->eval(q.uv) * fresnelConductor(dot(wo, m), eta_, k_) * value;
}

float RoughConductorBsdf::pdf(const BsdfQuery&, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return 0.0f;
    const Vec3 m = normalize(wo + wi);
    const float cosIM = dot(wi, m);
    if (!(cosIM > 0)) return 0.0f;
    // Reflection maps the normal density to directions with Jacobian 1 / (4 |wi.m|).
    const float result = distr_.pdf(wo, m) / (4.0f * cosIM);
    return std::isfinite(result) ? result : 0.0f;
}

std::optional<BsdfSample> RoughConductorBsdf::sample(const BsdfQuery& q, const Vec3& wo, float,
                                                     Vec2 u) const {
    if (wo.z <= 0) return std::nullopt;
    const Vec3 m = distr_.sample(wo, u);
    BsdfSample s;
    s.wi = reflect(wo, m);
    if (s.wi.z <= 0) return std::nullopt;
    s.pdf = pdf(q, wo, s.wi);
    if (!(s.pdf > 0)) return std::nullopt;
    s.weight = eval(q, wo, s.wi) / s.pdf;
    if (!s.weight.isFinite()) return std::nullopt;
    s.eta = 1.0f;
    s.lobe = kLobeGlossy | kLobeReflection;
    return s;
}

Rgb RoughConductorBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(specularReflectance_->eval(q.uv));
}

}  // namespace ears
