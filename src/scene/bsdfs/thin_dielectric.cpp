#include "scene/bsdfs/thin_dielectric.h"

#include <cmath>
#include <utility>

#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

ThinDielectricBsdf::ThinDielectricBsdf(float eta, TextureRef specularReflectance,
                                       TextureRef specularTransmittance)
    : eta_(eta),
      specularReflectance_(std::move(specularReflectance)),
      specularTransmittance_(std::move(specularTransmittance)) {}

float ThinDielectricBsdf::slabReflectance(float cosTheta) const {
    const float r = fresnelDielectric(std::fabs(cosTheta), eta_).reflectance;
    // Geometric series of internal bounces; r = 1 (grazing) stays 1.
    return r < 1.0f ? 2.0f * r / (1.0f + r) : 1.0f;
}

std::optional<BsdfSample> ThinDielectricBsdf::sample(const BsdfQuery& q, const Vec3& wo,
                                                     float uLobe, Vec2) const {
    if (wo.z == 0) return std::nullopt;
    const float r = slabReflectance(wo.z);
    BsdfSample s;
    s.eta = 1.0f;
    if (uLobe < r) {
        s.wi = reflectLocal(wo);
        s.pdf = r;
        s.weight = specularReflectance_->eval(q.uv);
        s.lobe = kLobeDelta | kLobeReflection;
    } else {
        s.wi = -wo;
        s.pdf = 1.0f - r;
        s.weight = specularTransmittance_->eval(q.uv);
        s.lobe = kLobeNull | kLobeDelta | kLobeTransmission;
    }
    return s;
}

Rgb ThinDielectricBsdf::nullTransmission(const BsdfQuery& q, const Vec3& wo) const {
    return specularTransmittance_->eval(q.uv) * (1.0f - slabReflectance(wo.z));
}

Rgb ThinDielectricBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(specularReflectance_->eval(q.uv) + specularTransmittance_->eval(q.uv));
}

}  // namespace ears
