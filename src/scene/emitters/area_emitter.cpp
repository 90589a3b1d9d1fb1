#include "scene/emitters/area_emitter.h"

#include "scene/emitters/emitter_geometry.h"
#include "scene/shape.h"

namespace ears {

std::optional<EmitterSample> AreaEmitter::sample(const Vec3& ref, Vec2 u) const {
    if (!shape_) return std::nullopt;
    const std::optional<ShapeSample> ss = shape_->sampleFrom(ref, u);
    if (!ss || !(ss->pdf > 0) || !std::isfinite(ss->pdf)) return std::nullopt;
    EmitterSample s;
    if (!directionBetween(ref, ss->p, &s.wi, &s.dist)) return std::nullopt;
    // One-sided: the light must face the reference point.
    if (dot(ss->n, s.wi) >= 0) return std::nullopt;
    s.p = ss->p;
    s.n = ss->n;
    s.radiance = radiance_->eval(ss->uv);
    s.pdf = ss->pdf;
    return s;
}

float AreaEmitter::pdfSurface(const Vec3& ref, const SurfaceInteraction& hit) const {
    if (!shape_) return 0.0f;
    const float pdf = shape_->pdfFrom(ref, hit);
    return std::isfinite(pdf) && pdf > 0 ? pdf : 0.0f;
}

Rgb AreaEmitter::radianceSurface(const SurfaceInteraction& hit, const Vec3& w) const {
    if (dot(hit.ng, w) <= 0) return {};
    return radiance_->eval(hit.uv);
}

float AreaEmitter::power() const {
    if (!shape_) return 0.0f;
    return kPi * shape_->surfaceArea() * radiance_->mean().average();
}

}  // namespace ears
