#include "scene/bsdfs/rough_plastic.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/warp.h"
#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

RoughPlasticBsdf::RoughPlasticBsdf(float eta, const MicrofacetDistribution& distribution,
                                   TextureRef diffuseReflectance, TextureRef specularReflectance,
                                   bool nonlinear)
    : eta_(eta),
      invEta2_(1.0f / (eta * eta)),
      distr_(distribution),
      diffuseReflectance_(std::move(diffuseReflectance)),
      specularReflectance_(std::move(specularReflectance)),
      nonlinear_(nonlinear) {
    const float d = diffuseReflectance_->mean().average();
    const float s = specularReflectance_->mean().average();
    specularSamplingWeight_ = d + s > 0 ? s / (d + s) : 0.5f;

    // Same nodes as Mitsuba: cosines linspace(0, 1, 64), the first clamped to 1e-6; the
    // internal reflectance is 2 * mean(R(mu) mu) over those nodes.
    double internal = 0;
    for (int i = 0; i < kTableSize; ++i) {
        const float mu = std::max(1e-6f, static_cast<float>(i) / (kTableSize - 1));
        const Vec3 w(safeSqrt(1.0f - mu * mu), 0.0f, mu);
        transmittance_[i] = microfacetTransmittance(distr_, w, eta_);
        internal += microfacetReflectance(distr_, w, 1.0f / eta_) * mu;
    }
    internalReflectance_ = static_cast<float>(2.0 * internal / kTableSize);
}

float RoughPlasticBsdf::externalTransmittance(float cosTheta) const {
    const float x = clampValue(cosTheta, 0.0f, 1.0f) * (kTableSize - 1);
    const int i = std::min(static_cast<int>(x), kTableSize - 2);
    const float t = x - static_cast<float>(i);
    return (1.0f - t) * transmittance_[i] + t * transmittance_[i + 1];
}

float RoughPlasticBsdf::specularProbability(float cosWo) const {
    const float ti = externalTransmittance(cosWo);
    const float ps = (1.0f - ti) * specularSamplingWeight_;
    const float pd = ti * (1.0f - specularSamplingWeight_);
    return ps + pd > 0 ? ps / (ps + pd) : 0.5f;
}

Rgb RoughPlasticBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return {};
    Rgb result;
    const Vec3 m = normalize(wo + wi);
    const float D = distr_.D(m);
    if (D > 0) {
        const float F = fresnelDielectric(dot(wo, m), eta_).reflectance;
        const float value = F * D * distr_.G(wo, wi, m) / (4.0f * wo.z);
        if (std::isfinite(value)) result = specularReflectance_->eval(q.uv) * value;
    }
    Rgb r = diffuseReflectance_->eval(q.uv);
    if (nonlinear_) {
        r = r / (Rgb(1.0f) - r * internalReflectance_);
    } else {
        r = r / (1.0f - internalReflectance_);
    }
    const float ti = externalTransmittance(wo.z), to = externalTransmittance(wi.z);
    result += r * (kInvPi * invEta2_ * wi.z * ti * to);
    return result;
}

float RoughPlasticBsdf::pdf(const BsdfQuery&, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return 0.0f;
    const float probSpecular = specularProbability(wo.z);
    const Vec3 m = normalize(wo + wi);
    float specular = 0.0f;
    const float cosIM = dot(wi, m);
    if (cosIM > 0) specular = distr_.pdf(wo, m) / (4.0f * cosIM);
    if (!std::isfinite(specular)) specular = 0.0f;
    return probSpecular * specular + (1.0f - probSpecular) * cosineHemispherePdf(wi);
}

std::optional<BsdfSample> RoughPlasticBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                                   Vec2 u) const {
    if (wo.z <= 0) return std::nullopt;
    BsdfSample s;
    if (uLobe < specularProbability(wo.z)) {
        s.wi = reflect(wo, distr_.sample(wo, u));
        if (s.wi.z <= 0) return std::nullopt;
        s.lobe = kLobeGlossy | kLobeReflection;
    } else {
        s.wi = squareToCosineHemisphere(u);
        s.lobe = kLobeDiffuse | kLobeReflection;
    }
    // One-sample MIS over both lobes: the density is the mixture, the weight the full BSDF.
    s.pdf = pdf(q, wo, s.wi);
    if (!(s.pdf > 0)) return std::nullopt;
    s.weight = eval(q, wo, s.wi) / s.pdf;
    if (!s.weight.isFinite()) return std::nullopt;
    s.eta = 1.0f;
    return s;
}

Rgb RoughPlasticBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(diffuseReflectance_->eval(q.uv) + specularReflectance_->eval(q.uv));
}

}  // namespace ears
