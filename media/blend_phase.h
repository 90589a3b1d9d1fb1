// A mixture of two phase functions (Mitsuba 3's `blendphase`): (1 - w) p0 + w p1 with a
// constant weight w in [0, 1]. Sampling picks a component with probability (1 - w) / w
// (reusing the first random number) and reports the mixture's pdf, so with exactly
// sampled components the mixture is sampled exactly too.
#pragma once

#include "media/phase_function.h"

namespace ears {

class BlendPhase final : public PhaseFunction {
public:
    // Throws std::invalid_argument unless 0 <= weight <= 1 and both components exist.
    BlendPhase(PhaseRef first, PhaseRef second, float weight);
    float eval(const Vec3& wo, const Vec3& wi) const override;
    float pdf(const Vec3& wo, const Vec3& wi) const override;
    PhaseSample sample(const Vec3& wo, Vec2 u) const override;
    float meanCosine() const override;
    float anisotropy() const override;
    std::string name() const override { return "blendphase"; }

private:
    PhaseRef first_, second_;
    float weight_;  // of the second component
};

}  // namespace ears
