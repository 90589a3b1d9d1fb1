#include "scene/bsdfs/plastic.h"

#include <utility>

#include "core/warp.h"
#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

PlasticBsdf::PlasticBsdf(float eta, TextureRef diffuseReflectance, TextureRef specularReflectance,
                         bool nonlinear)
    : eta_(eta),
      invEta2_(1.0f / (eta * eta)),
      fdrInt_(fresnelDiffuseReflectance(1.0f / eta)),
      diffuseReflectance_(std::move(diffuseReflectance)),
      specularReflectance_(std::move(specularReflectance)),
      nonlinear_(nonlinear) {
    // Steer lobe selection by the mean albedos of the two components (as Mitsuba does).
    const float d = diffuseReflectance_->mean().average();
    const float s = specularReflectance_->mean().average();
    specularSamplingWeight_ = d + s > 0 ? s / (d + s) : 0.5f;
}

float PlasticBsdf::specularProbability(float cosWo) const {
    const float fi = fresnelDielectric(cosWo, eta_).reflectance;
    const float ps = fi * specularSamplingWeight_;
    const float pd = (1.0f - fi) * (1.0f - specularSamplingWeight_);
    return ps + pd > 0 ? ps / (ps + pd) : 0.5f;
}

Rgb PlasticBsdf::diffuseTerm(const BsdfQuery& q, float cosWo, float cosWi) const {
    const float fo = fresnelDielectric(cosWo, eta_).reflectance;
    const float fi = fresnelDielectric(cosWi, eta_).reflectance;
    Rgb r = diffuseReflectance_->eval(q.uv);
    if (nonlinear_) {
        r = r / (Rgb(1.0f) - r * fdrInt_);
    } else {
        r = r / (1.0f - fdrInt_);
    }
    return r * (invEta2_ * (1.0f - fo) * (1.0f - fi) * cosWi * kInvPi);
}

Rgb PlasticBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return {};
    return diffuseTerm(q, wo.z, wi.z);
}

float PlasticBsdf::pdf(const BsdfQuery&, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return 0.0f;
    return (1.0f - specularProbability(wo.z)) * cosineHemispherePdf(wi);
}

std::optional<BsdfSample> PlasticBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                              Vec2 u) const {
    if (wo.z <= 0) return std::nullopt;
    const float probSpecular = specularProbability(wo.z);
    BsdfSample s;
    s.eta = 1.0f;
    if (uLobe < probSpecular) {
        const float fo = fresnelDielectric(wo.z, eta_).reflectance;
        s.wi = reflectLocal(wo);
        s.pdf = probSpecular;
        s.weight = specularReflectance_->eval(q.uv) * (fo / probSpecular);
        s.lobe = kLobeDelta | kLobeReflection;
        return s;
    }
    s.wi = squareToCosineHemisphere(u);
    s.pdf = (1.0f - probSpecular) * cosineHemispherePdf(s.wi);
    if (!(s.pdf > 0)) return std::nullopt;
    s.weight = diffuseTerm(q, wo.z, s.wi.z) / s.pdf;
    s.lobe = kLobeDiffuse | kLobeReflection;
    return s;
}

Rgb PlasticBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(diffuseReflectance_->eval(q.uv) + specularReflectance_->eval(q.uv));
}

}  // namespace ears
