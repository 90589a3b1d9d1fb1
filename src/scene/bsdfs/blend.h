// Mitsuba's `blendbsdf`: a linear mix (1 - w) f0 + w f1 of two BSDFs with a weight texture
// w in [0, 1]. Components are picked with probability (1 - w, w); smooth samples report
// the mixture's density and weight so they stay consistent with eval()/pdf() for MIS.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class BlendBsdf final : public Bsdf {
public:
    BlendBsdf(TextureRef weight, BsdfRef first, BsdfRef second);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    bool isAnisotropic() const override { return anisotropic_; }
    uint32_t lobes() const override { return lobes_; }
    Rgb albedo(const BsdfQuery& q) const override;

private:
    float weightAt(const BsdfQuery& q) const;

    TextureRef weight_;
    BsdfRef first_, second_;
    // Computed once, so that nested blends cost linear, not exponential, time to query.
    uint32_t lobes_ = 0;
    bool anisotropic_ = false;
};

}  // namespace ears
