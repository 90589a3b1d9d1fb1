#include "scene/emitters/constant_emitter.h"

#include "core/warp.h"
#include "scene/emitters/emitter_geometry.h"

namespace ears {

void ConstantEmitter::preprocess(const Vec3& sceneCenter, float sceneRadius) {
    sceneCenter_ = sceneCenter;
    sceneRadius_ = sceneRadius > 0 && std::isfinite(sceneRadius) ? sceneRadius : 1.0f;
}

std::optional<EmitterSample> ConstantEmitter::sample(const Vec3& ref, Vec2 u) const {
    EmitterSample s;
    s.wi = squareToUniformSphere(u);
    s.dist = kInfinity;
    s.p = pointBeyondScene(ref, s.wi, sceneCenter_, sceneRadius_);
    s.radiance = radiance_;
    s.pdf = uniformSpherePdf();
    return s;
}

float ConstantEmitter::pdfEscaped(const Vec3& ref, const Vec3& d) const {
    (void)ref;
    (void)d;
    return uniformSpherePdf();
}

float ConstantEmitter::power() const {
    return radiance_.average() * kPi * 4.0f * kPi * sqr(sceneRadius_);
}

}  // namespace ears
