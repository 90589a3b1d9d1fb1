#include "scene/bsdfs/two_sided.h"

#include <cmath>
#include <utility>

namespace ears {

namespace {
Vec3 flipZ(const Vec3& w) { return {w.x, w.y, -w.z}; }
}  // namespace

TwoSidedBsdf::TwoSidedBsdf(BsdfRef front, BsdfRef back)
    : front_(std::move(front)), back_(back ? std::move(back) : front_) {
    lobes_ = front_->lobes();
    anisotropic_ = front_->isAnisotropic();
    if (back_ != front_) {
        lobes_ |= back_->lobes();
        anisotropic_ = anisotropic_ || back_->isAnisotropic();
    }
}

Rgb TwoSidedBsdf::albedo(const BsdfQuery& q) const {
    const Rgb front = front_->albedo(q);
    if (back_ == front_) return front;
    const Rgb back = back_->albedo(q);
    return Rgb(std::fmax(front.r, back.r), std::fmax(front.g, back.g), std::fmax(front.b, back.b));
}

Rgb TwoSidedBsdf::eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z >= 0) return front_->eval(q, wo, wi);
    return back_->eval(q, flipZ(wo), flipZ(wi));
}

float TwoSidedBsdf::pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const {
    if (wo.z >= 0) return front_->pdf(q, wo, wi);
    return back_->pdf(q, flipZ(wo), flipZ(wi));
}

std::optional<BsdfSample> TwoSidedBsdf::sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                               Vec2 u) const {
    if (wo.z >= 0) return front_->sample(q, wo, uLobe, u);
    auto s = back_->sample(q, flipZ(wo), uLobe, u);
    if (s) s->wi = flipZ(s->wi);
    return s;
}

}  // namespace ears
