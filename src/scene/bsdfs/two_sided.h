// Mitsuba's `twosided` adapter: makes one-sided reflection models usable from both sides.
// When wo is below the surface, both directions are mirrored to the upper hemisphere and
// the back BSDF (the front one unless a second was given) is used.
#pragma once

#include "scene/bsdf.h"

namespace ears {

class TwoSidedBsdf final : public Bsdf {
public:
    // `back` may be null: the front BSDF is then used on both sides.
    TwoSidedBsdf(BsdfRef front, BsdfRef back = nullptr);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    bool isAnisotropic() const override { return anisotropic_; }
    uint32_t lobes() const override { return lobes_; }
    // The query does not say which side is seen, so the larger of the two per channel:
    // classic RR survives on throughput x albedo, and the front's alone killed every path
    // on a reflecting back side behind a black front (a survival of 0, a biased image).
    Rgb albedo(const BsdfQuery& q) const override;

private:
    BsdfRef front_, back_;
    // Computed once: asking both children on every call doubles the work per nesting
    // level (front and back are the same object when one BSDF is given), exponential in
    // the depth of nested twosided BSDFs.
    uint32_t lobes_ = 0;
    bool anisotropic_ = false;
};

}  // namespace ears
