#include "scene/emitters/spot_emitter.h"

#include "scene/emitters/emitter_geometry.h"

namespace ears {

SpotEmitter::SpotEmitter(const Transform& toWorld, const Rgb& intensity, float cutoffAngleDeg,
                         float beamWidthDeg)
    : toWorld_(toWorld),
      position_(toWorld.applyPoint(Vec3(0.0f))),
      intensity_(intensity),
      cutoff_(degToRad(cutoffAngleDeg)),
      beamWidth_(degToRad(std::min(beamWidthDeg, cutoffAngleDeg))),
      cosCutoff_(std::cos(cutoff_)),
      cosBeamWidth_(std::cos(beamWidth_)) {}

float SpotEmitter::falloff(const Vec3& localDir) const {
    const float len = length(localDir);
    if (!(len > 0)) return 0.0f;
    const float cosTheta = localDir.z / len;
    if (cosTheta <= cosCutoff_) return 0.0f;
    if (cosTheta >= cosBeamWidth_) return 1.0f;
    // Only reached when beamWidth < cutoff, so the division is safe.
    const float t = (cutoff_ - safeAcos(cosTheta)) / (cutoff_ - beamWidth_);
    return clampValue(t, 0.0f, 1.0f);
}

std::optional<EmitterSample> SpotEmitter::sample(const Vec3& ref, Vec2 u) const {
    (void)u;
    EmitterSample s;
    if (!directionBetween(ref, position_, &s.wi, &s.dist)) return std::nullopt;
    // Direction of emission (light -> reference point) in the light's own frame; going
    // through the inverse transform keeps this right for any to_world, as Mitsuba does.
    const float f = falloff(toWorld_.inverse().applyVector(-s.wi));
    if (f <= 0) return std::nullopt;
    s.p = position_;
    s.radiance = intensity_ * (f / (s.dist * s.dist));
    if (!s.radiance.isFinite()) return std::nullopt;
    s.pdf = 1.0f;
    s.delta = true;
    return s;
}

float SpotEmitter::power() const {
    // Intensity integrated over the cone, with the ramp approximated by its mid angle.
    const float midAngle = 0.5f * (cutoff_ + beamWidth_);
    return intensity_.average() * kTwoPi * (1.0f - std::cos(midAngle));
}

}  // namespace ears
