#include "scene/bsdfs/blend.h"

#include <utility>

#include "scene/bsdfs/bsdf_common.h"

namespace ears {

BlendBsdf::BlendBsdf(TextureRef weight, BsdfRef first, BsdfRef second)
    : weight_(std::move(weight)),
      first_(std::move(first)),
      second_(std::move(second)),
      lobes_(first_->lobes() | second_->lobes()),
      anisotropic_(first_->isAnisotropic() || second_->isAnisotropic()) {}

float BlendBsdf::weightAt(const BsdfQuery& q) const {
    return clampValue(weight_->eval(q.uv).average(), 0.0f, 1.0f);
}

Rgb BlendBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    const float w = weightAt(q);
    return first_->eval(q, wo, wi) * (1.0f - w) + second_->eval(q, wo, wi) * w;
}

float BlendBsdf::pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    const float w = weightAt(q);
    return first_->pdf(q, wo, wi) * (1.0f - w) + second_->pdf(q, wo, wi) * w;
}

std::optional<BsdfSample> BlendBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                            Vec2 u) const {
    const float w = weightAt(q);
    const bool pickSecond = uLobe < w;
    // Reuse uLobe inside the chosen component.
    const float uInner = pickSecond ? uLobe / w : (uLobe - w) / (1.0f - w);
    const Bsdf& chosen = pickSecond ? *second_ : *first_;
    const float probability = pickSecond ? w : 1.0f - w;
    auto s = chosen.sample(q, wo, std::min(uInner, kOneMinusEpsilon), u);
    if (!s) return std::nullopt;
    if (s->isDelta()) {
        // The component's weight already is its value over its own discrete probability;
        // the blend factor and the selection probability cancel.
        s->pdf *= probability;
        return s;
    }
    s->pdf = pdf(q, wo, s->wi);
    if (!(s->pdf > 0)) return std::nullopt;
    s->weight = eval(q, wo, s->wi) / s->pdf;
    return s;
}

Rgb BlendBsdf::albedo(const BsdfQuery& q) const {
    const float w = weightAt(q);
    return clamp01(first_->albedo(q) * (1.0f - w) + second_->albedo(q) * w);
}

}  // namespace ears
