#include "scene/bsdfs/mask.h"

#include <utility>

#include "scene/bsdfs/bsdf_common.h"

namespace ears {

MaskBsdf::MaskBsdf(TextureRef opacity, BsdfRef nested)
    : opacity_(std::move(opacity)), nested_(std::move(nested)) {}

float MaskBsdf::opacityAt(const BsdfQuery& q) const {
    return clampValue(opacity_->eval(q.uv).average(), 0.0f, 1.0f);
}

Rgb MaskBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    return nested_->eval(q, wo, wi) * opacityAt(q);
}

float MaskBsdf::pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    return nested_->pdf(q, wo, wi) * opacityAt(q);
}

std::optional<BsdfSample> MaskBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                           Vec2 u) const {
    const float opacity = opacityAt(q);
    if (uLobe >= opacity) {
        BsdfSample s;
        s.wi = -wo;
        s.weight = Rgb(1.0f);
        s.pdf = 1.0f - opacity;
        s.eta = 1.0f;
        s.lobe = kLobeNull | kLobeDelta | kLobeTransmission;
        return s;
    }
    auto s = nested_->sample(q, wo, std::min(uLobe / opacity, kOneMinusEpsilon), u);
    if (!s) return std::nullopt;
    // Selection probability and opacity factor cancel in the weight.
    s->pdf *= opacity;
    return s;
}

Rgb MaskBsdf::nullTransmission(const BsdfQuery& q, const Vec3& wo) const {
    const float opacity = opacityAt(q);
    return Rgb(1.0f - opacity) + nested_->nullTransmission(q, wo) * opacity;
}

Rgb MaskBsdf::albedo(const BsdfQuery& q) const {
    const float opacity = opacityAt(q);
    return clamp01(nested_->albedo(q) * opacity + Rgb(1.0f - opacity));
}

}  // namespace ears
