// Mitsuba's `spot` light: a point source at the origin of `to_world` shining along its +z
// axis. Full intensity inside `beamWidth`, zero beyond `cutoffAngle`, and in between the
// intensity ramps linearly in angle (Mitsuba 0.5 and 3 both use this linear profile).
#pragma once

#include "core/transform.h"
#include "scene/emitter.h"

namespace ears {

class SpotEmitter final : public Emitter {
public:
    // Angles in degrees, 0 < beamWidth <= cutoffAngle <= 180 (checked by the factory).
    SpotEmitter(const Transform& toWorld, const Rgb& intensity, float cutoffAngleDeg,
                float beamWidthDeg);

    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    bool isDelta() const override { return true; }
    float power() const override;

    // Fraction of the peak intensity emitted along `localDir` (in the light's frame, +z is
    // the axis; need not be normalized).
    float falloff(const Vec3& localDir) const;

private:
    Transform toWorld_;
    Vec3 position_;
    Rgb intensity_;
    float cutoff_, beamWidth_;  // radians
    float cosCutoff_, cosBeamWidth_;
};

}  // namespace ears
