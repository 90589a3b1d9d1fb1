#include "scene/bsdfs/dielectric.h"

#include <utility>

#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

DielectricBsdf::DielectricBsdf(float eta, TextureRef specularReflectance,
                               TextureRef specularTransmittance)
    : eta_(eta),
      specularReflectance_(std::move(specularReflectance)),
      specularTransmittance_(std::move(specularTransmittance)) {}

std::optional<BsdfSample> DielectricBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                                 Vec2) const {
    if (wo.z == 0) return std::nullopt;
    const DielectricFresnel f = fresnelDielectric(wo.z, eta_);
    BsdfSample s;
    if (uLobe < f.reflectance) {
        s.wi = reflectLocal(wo);
        s.pdf = f.reflectance;
        // F / pdf = 1.
        s.weight = specularReflectance_->eval(q.uv);
        s.eta = 1.0f;
        s.lobe = kLobeDelta | kLobeReflection;
    } else {
        s.wi = normalize(Vec3(-f.etaTI * wo.x, -f.etaTI * wo.y, f.cosThetaT));
        s.pdf = 1.0f - f.reflectance;
        // (1 - F) / pdf = 1; radiance is compressed into the smaller solid angle by
        // (eta_i / eta_t)^2 (Veach 1997, Sec. 5.2), i.e. Mitsuba's radiance mode.
        s.weight = specularTransmittance_->eval(q.uv) * (f.etaTI * f.etaTI);
        s.eta = f.etaIT;
        s.lobe = kLobeDelta | kLobeTransmission;
    }
    return s;
}

Rgb DielectricBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(specularReflectance_->eval(q.uv) + specularTransmittance_->eval(q.uv));
}

}  // namespace ears
