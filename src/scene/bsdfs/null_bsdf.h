// The `null` BSDF: an index-matched boundary that does not scatter (medium boundaries).
// lobes() is exactly kLobeNull, so Bsdf::isNull() holds and the integrator continues the
// ray straight through without counting a scattering vertex. For code that samples it
// anyway, sample() returns the pass-through wi = -wo with weight 1, as a discrete event of
// probability 1 (pdf = 1, lobe = null | delta | transmission, eta = 1).
#pragma once

#include "scene/bsdf.h"

namespace ears {

class NullBsdf final : public Bsdf {
public:
    Rgb eval(const BsdfQuery&, const Vec3&, const Vec3&) const override { return {}; }
    float pdf(const BsdfQuery&, const Vec3&, const Vec3&) const override { return 0.0f; }
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeNull; }
    // Everything passes: roulette must not be driven by a null boundary.
    Rgb albedo(const BsdfQuery&) const override { return Rgb(1.0f); }
};

}  // namespace ears
