// Mitsuba's `area` light: a shape whose surface emits radiance L(uv) (a texture) on the
// side its geometric normal points to. Sampling is delegated to the bound shape.
#pragma once

#include "scene/emitter.h"
#include "scene/texture.h"

namespace ears {

class AreaEmitter final : public Emitter {
public:
    explicit AreaEmitter(TextureRef radiance) : radiance_(std::move(radiance)) {}

    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    float pdfSurface(const Vec3& ref, const SurfaceInteraction& hit) const override;
    // L(hit.uv) when w leaves the front side (dot(ng, w) > 0), else zero: one-sided.
    Rgb radianceSurface(const SurfaceInteraction& hit, const Vec3& w) const override;

    // pi * area * mean radiance: the flux of a Lambertian emitter.
    float power() const override;
    void setShape(const Shape* shape) override { shape_ = shape; }
    const Shape* shape() const { return shape_; }

private:
    TextureRef radiance_;
    const Shape* shape_ = nullptr;
};

}  // namespace ears
