#include "scene/camera.h"

#include <cmath>

namespace ears {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : toWorld_(desc.toWorld), width_(width), height_(height), nearClip_(desc.nearClip),
      farClip_(desc.farClip) {
    origin_ = toWorld_.applyPoint(Vec3(0, 0, 0));
    axisX_ = toWorld_.applyVector(Vec3(1, 0, 0));
    axisY_ = toWorld_.applyVector(Vec3(0, 1, 0));
    axisZ_ = toWorld_.applyVector(Vec3(0, 0, 1));
    const float aspect = float(width) / float(height);
    const float halfFov = degToRad(desc.fovDegrees) * 0.5f;
    FovAxis axis = desc.fovAxis;
    if (axis == FovAxis::Smaller) axis = aspect > 1 ? FovAxis::Y : FovAxis::X;
    if (axis == FovAxis::Larger) axis = aspect > 1 ? FovAxis::X : FovAxis::Y;
    // Convert the given angle to the horizontal half-angle tangent.
    float tanX = std::tan(halfFov);
    if (axis == FovAxis::Y) tanX = std::tan(halfFov) * aspect;
    if (axis == FovAxis::Diagonal)
        tanX = std::tan(halfFov) * aspect / std::sqrt(aspect * aspect + 1.0f);
    tanHalfX_ = tanX;
    tanHalfY_ = tanX / aspect;
}

Ray Camera::generateRay(Vec2 filmPos) const {
    // Mitsuba's camera space: +z forward, +x to the image's left, +y up.
    const float sx = filmPos.x / float(width_);
    const float sy = filmPos.y / float(height_);
    const Vec3 local = normalize(Vec3((1.0f - 2.0f * sx) * tanHalfX_, (1.0f - 2.0f * sy) * tanHalfY_, 1.0f));
    Ray ray;
    ray.o = origin_;
    ray.d = normalize(axisX_ * local.x + axisY_ * local.y + axisZ_ * local.z);
    // Near and far clip planes are distances along the optical axis.
    ray.tMin = nearClip_ / local.z;
    ray.tMax = farClip_ / local.z;
    return ray;
}

}  // namespace ears
