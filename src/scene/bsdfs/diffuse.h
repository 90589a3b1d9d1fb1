// Lambertian reflection (Mitsuba's `diffuse`), one-sided: black from below.
#pragma once

#include "scene/bsdf.h"
#include "scene/texture.h"

namespace ears {

class DiffuseBsdf final : public Bsdf {
public:
    explicit DiffuseBsdf(TextureRef reflectance);

    Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const override;
    std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                     Vec2 u) const override;
    uint32_t lobes() const override { return kLobeDiffuse | kLobeReflection; }
    Rgb albedo(const BsdfQuery& q) const override;

private:
    TextureRef reflectance_;
};

}  // namespace ears
