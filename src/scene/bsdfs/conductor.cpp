#include "scene/bsdfs/conductor.h"

#include <utility>

#include "scene/bsdfs/bsdf_common.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

ConductorBsdf::ConductorBsdf(Rgb eta, Rgb k, TextureRef specularReflectance)
    : eta_(eta), k_(k), specularReflectance_(std::move(specularReflectance)) {}

std::optional<BsdfSample> ConductorBsdf::sample(const BsdfQuery& q, const Vec3& wo, float,
                                                Vec2) const {
    if (wo.z <= 0) return std::nullopt;
    BsdfSample s;
    s.wi = reflectLocal(wo);
    s.pdf = 1.0f;
    s.weight = specularReflectance_->eval(q.uv) * fresnelConductor(wo.z, eta_, k_);
    s.eta = 1.0f;
    s.lobe = kLobeDelta | kLobeReflection;
    return s;
}

Rgb ConductorBsdf::albedo(const BsdfQuery& q) const {
    return clamp01(specularReflectance_->eval(q.uv));
}

}  // namespace ears
