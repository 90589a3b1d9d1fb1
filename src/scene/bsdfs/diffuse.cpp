#include "scene/bsdfs/diffuse.h"

#include <utility>

#include "core/warp.h"
#include "scene/bsdfs/bsdf_common.h"

namespace ears {

DiffuseBsdf::DiffuseBsdf(TextureRef reflectance) : reflectance_(std::move(reflectance)) {}

Rgb DiffuseBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return {};
    return reflectance_->eval(q.uv) * (wi.z * kInvPi);
}

float DiffuseBsdf::pdf(const BsdfQuery&, const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return 0.0f;
    return cosineHemispherePdf(wi);
}

std::optional<BsdfSample> DiffuseBsdf::sample(const BsdfQuery& q, const Vec3& wo, float,
                                              Vec2 u) const {
    if (wo.z <= 0) return std::nullopt;
    BsdfSample s;
    s.wi = squareToCosineHemisphere(u);
    s.pdf = cosineHemispherePdf(s.wi);
    if (!(s.pdf > 0)) return std::nullopt;  // sample exactly on the horizon
    // f cos / pdf = (R / pi) cos / (cos / pi) = R.
    s.weight = reflectance_->eval(q.uv);
    s.lobe = kLobeDiffuse | kLobeReflection;
    return s;
}

Rgb DiffuseBsdf::albedo(const BsdfQuery& q) const { return clamp01(reflectance_->eval(q.uv)); }

}  // namespace ears
