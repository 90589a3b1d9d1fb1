#include "scene/emitters/point_emitter.h"

#include "scene/emitters/emitter_geometry.h"

namespace ears {

std::optional<EmitterSample> PointEmitter::sample(const Vec3& ref, Vec2 u) const {
    (void)u;
    EmitterSample s;
    if (!directionBetween(ref, position_, &s.wi, &s.dist)) return std::nullopt;
    const float invDist2 = 1.0f / (s.dist * s.dist);  // may underflow to 0, never NaN
    s.p = position_;
    s.radiance = intensity_ * invDist2;
    if (!s.radiance.isFinite()) return std::nullopt;  // reference point (almost) on the light
    s.pdf = 1.0f;
    s.delta = true;
    return s;
}

}  // namespace ears
