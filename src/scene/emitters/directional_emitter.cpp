#include "scene/emitters/directional_emitter.h"

#include "scene/emitters/emitter_geometry.h"

namespace ears {

DirectionalEmitter::DirectionalEmitter(const Vec3& direction, const Rgb& irradiance)
    : direction_(normalize(direction)), irradiance_(irradiance) {}

void DirectionalEmitter::preprocess(const Vec3& sceneCenter, float sceneRadius) {
    sceneCenter_ = sceneCenter;
    sceneRadius_ = sceneRadius > 0 && std::isfinite(sceneRadius) ? sceneRadius : 1.0f;
}

std::optional<EmitterSample> DirectionalEmitter::sample(const Vec3& ref, Vec2 u) const {
    (void)u;
    EmitterSample s;
    s.wi = -direction_;
    s.dist = kInfinity;
    // A stand-in position outside the scene, in case a caller wants a finite point.
    s.p = pointBeyondScene(ref, s.wi, sceneCenter_, sceneRadius_);
    s.radiance = irradiance_;
    s.pdf = 1.0f;
    s.delta = true;
    return s;
}

}  // namespace ears
