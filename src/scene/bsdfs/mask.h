// Mitsuba's `mask`: an opacity mask over a nested BSDF. With probability 1 - opacity the
// surface is not there: the path passes straight through (a null-lobe event, wi = -wo,
// weight 1, lobe = null | delta | transmission, as for the `null` BSDF); otherwise the
// nested BSDF scatters, scaled by the opacity. lobes() contains kLobeNull plus the nested
// lobes, so isNull() is false: integrators must treat a sampled null lobe as pass-through.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class MaskBsdf final : public Bsdf {
public:
    MaskBsdf(TextureRef opacity, BsdfRef nested);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    bool isAnisotropic() const override { return nested_->isAnisotropic(); }
    uint32_t lobes() const override { return nested_->lobes() | kLobeNull; }
    Rgb albedo(const BsdfQuery& q) const override;
    // 1 - opacity, plus what passes through the nested BSDF where the mask is opaque.
    Rgb nullTransmission(const BsdfQuery& q, const Vec3& wo) const override;

private:
    float opacityAt(const BsdfQuery& q) const;

    TextureRef opacity_;
    BsdfRef nested_;
};

}  // namespace ears
