#include "scene/bsdfs/rough_dielectric.h"

#include <cmath>
#include <utility>

#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

RoughDielectricBsdf::RoughDielectricBsdf(float eta, const MicrofacetDistribution& distribution,
                                         TextureRef specularReflectance,
                                         TextureRef specularTransmittance)
    : eta_(eta),
      distr_(distribution),
      specularReflectance_(std::move(specularReflectance)),
      specularTransmittance_(std::move(specularTransmittance)) {}

bool RoughDielectricBsdf::halfVector(const Vec3& wo, const Vec3& wi, Vec3* m) const {
    if (wo.z == 0 || wi.z == 0) return false;
    const bool reflection = wo.z * wi.z > 0;
    const float etaRel = wo.z > 0 ? eta_ : 1.0f / eta_;
    // Reflection: wo + wi. Refraction: n_o wo + n_i wi, the normal of the facet that bends
    // one into the other (Walter et al. 2007, eq. 16).
    Vec3 h = reflection ? wo + wi : wo + wi * etaRel;
    const float len = length(h);
    if (!(len > 0) || !std::isfinite(len)) return false;
    h = h / len;
    if (h.z < 0) h = -h;
    // Both directions must see the facet from their own side of the macro surface.
    if (dot(wo, h) * wo.z <= 0 || dot(wi, h) * wi.z <= 0) return false;
    *m = h;
    return true;
}

Rgb RoughDielectricBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    Vec3 m;
    if (!halfVector(wo, wi, &m)) return {};
    const float D = distr_.D(m);
    if (D == 0) return {};
    const float F = fresnelDielectric(dot(wo, m), eta_).reflectance;
    const float G = distr_.G(wo, wi, m);
    if (wo.z * wi.z > 0) {
        return specularReflectance_->eval(q.uv) * (F * D * G / (4.0f * std::fabs(wo.z)));
    }
    const float etaRel = wo.z > 0 ? eta_ : 1.0f / eta_;
    const float denom = dot(wo, m) + etaRel * dot(wi, m);
    // Walter's BTDF times |cos wi| has a factor etaRel^2; radiance transport divides it by
    // etaRel^2 again (the solid-angle compression), so it cancels here.
    const float value =
        (1.0f - F) * D * G * std::fabs(dot(wo, m) * dot(wi, m)) / (std::fabs(wo.z) * denom * denom);
    if (!std::isfinite(value)) return {};
    return specularTransmittance_->eval(q.uv) * value;
}

float RoughDielectricBsdf::pdf(const BsdfQuery&, const Vec3& wo, const Vec3& wi) const {
    Vec3 m;
    if (!halfVector(wo, wi, &m)) return 0.0f;
    const bool reflection = wo.z * wi.z > 0;
    const Vec3 woUp = wo.z > 0 ? wo : -wo;
    const float pm = distr_.pdf(woUp, m);
    if (!(pm > 0)) return 0.0f;
    const float F = fresnelDielectric(dot(wo, m), eta_).reflectance;
    float jacobian;
    if (reflection) {
        jacobian = 1.0f / (4.0f * std::fabs(dot(wi, m)));
    } else {
        const float etaRel = wo.z > 0 ? eta_ : 1.0f / eta_;
        const float denom = dot(wo, m) + etaRel * dot(wi, m);
        jacobian = etaRel * etaRel * std::fabs(dot(wi, m)) / (denom * denom);
    }
    const float result = pm * (reflection ? F : 1.0f - F) * jacobian;
    return std::isfinite(result) ? result : 0.0f;
}

std::optional<BsdfSample> RoughDielectricBsdf::sample(const BsdfQuery& q, const Vec3& wo,
                                                      float uLobe, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    // Sample normals as seen from wo's side (the distribution is symmetric under z flip).
    const Vec3 woUp = wo.z > 0 ? wo : -wo;
    const Vec3 m = distr_.sample(woUp, u);
    const DielectricFresnel f = fresnelDielectric(dot(wo, m), eta_);
    BsdfSample s;
    if (uLobe < f.reflectance) {
        s.wi = reflect(wo, m);
        if (s.wi.z * wo.z <= 0) return std::nullopt;
        s.eta = 1.0f;
        s.lobe = kLobeGlossy | kLobeReflection;
    } else {
        s.wi = normalize(refractDirection(wo, m, f));
        if (s.wi.z * wo.z >= 0) return std::nullopt;
        s.eta = f.etaIT;
        s.lobe = kLobeGlossy | kLobeTransmission;
    }
    // Weight from eval / pdf of the direction (not of the sampled normal), so that the
    // sample is exactly consistent with eval() and pdf() for MIS.
    s.pdf = pdf(q, wo, s.wi);
    if (!(s.pdf > 0)) return std::nullopt;
    s.weight = eval(q, wo, s.wi) / s.pdf;
    if (!s.weight.isFinite()) return std::nullopt;
    return s;
}

Rgb RoughDielectricBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(specularReflectance_->eval(q.uv) + specularTransmittance_->eval(q.uv));
}

}  // namespace ears
