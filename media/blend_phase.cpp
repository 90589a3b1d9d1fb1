#include "media/blend_phase.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/math.h"

namespace ears {

BlendPhase::BlendPhase(PhaseRef first, PhaseRef second, float weight)
    : first_(std::move(first)), second_(std::move(second)), weight_(weight) {
    if (!first_ || !second_) throw std::invalid_argument("blendphase needs two phase functions");
    if (!(weight >= 0.0f && weight <= 1.0f))
        throw std::invalid_argument("blendphase weight must lie in [0, 1], got " +
                                    std::to_string(weight));
}

float BlendPhase::eval(const Vec3& wo, const Vec3& wi) const {
    return (1.0f - weight_) * first_->eval(wo, wi) + weight_ * second_->eval(wo, wi);
}

float BlendPhase::pdf(const Vec3& wo, const Vec3& wi) const {
    return (1.0f - weight_) * first_->pdf(wo, wi) + weight_ * second_->pdf(wo, wi);
}

PhaseSample BlendPhase::sample(const Vec3& wo, Vec2 u) const {
    // u.x < w picks the second component (as Mitsuba 3), rescaled to stay uniform.
    const bool second = u.x < weight_;
    const float ux = second ? u.x / weight_ : (u.x - weight_) / (1.0f - weight_);
    const Vec2 uc(std::min(ux, kOneMinusEpsilon), u.y);
    PhaseSample s = second ? second_->sample(wo, uc) : first_->sample(wo, uc);
    if (!(s.pdf > 0)) return {};
    const PhaseFunction& other = second ? *first_ : *second_;
    const float wChosen = second ? weight_ : 1.0f - weight_;
    const float value = wChosen * s.pdf * s.weight + (1.0f - wChosen) * other.eval(wo, s.wi);
    s.pdf = wChosen * s.pdf + (1.0f - wChosen) * other.pdf(wo, s.wi);
    s.weight = s.pdf > 0 ? value / s.pdf : 0.0f;
    return s;
}

float BlendPhase::meanCosine() const {
    return (1.0f - weight_) * first_->meanCosine() + weight_ * second_->meanCosine();
}

float BlendPhase::anisotropy() const {
    const float a0 = weight_ < 1.0f ? first_->anisotropy() : 0.0f;
    const float a1 = weight_ > 0.0f ? second_->anisotropy() : 0.0f;
    return std::max(a0, a1);
}

}  // namespace ears
