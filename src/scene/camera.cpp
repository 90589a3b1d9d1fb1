#include "scene/camera.h"

#include <cmath>

namespace ears {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : toWorld_(desc.toWorld),
      width_(width),
      height_(height),
      nearClip_(desc.nearClip),
      farClip_(desc.farClip) {
    origin_ = toWorld_.applyPoint(Vec3(0, 0, 0));
    axisX_ = toWorld_.applyVector(Vec3(1, 0, 0));
    axisY_ = toWorld_.applyVector(Vec3(0, 1, 0));
    axisZ_ = toWorld_.applyVector(Vec3(0, 0, 1));
    orthonormal_ =
        std::fabs(dot(axisX_, axisY_)) < 1e-5f && std::fabs(dot(axisX_, axisZ_)) < 1e-5f &&
        std::fabs(dot(axisY_, axisZ_)) < 1e-5f && std::fabs(length(axisX_) - 1) < 1e-5f &&
        std::fabs(length(axisY_) - 1) < 1e-5f && std::fabs(length(axisZ_) - 1) < 1e-5f;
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
    const float x = (1.0f - 2.0f * sx) * tanHalfX_, y = (1.0f - 2.0f * sy) * tanHalfY_;
    const Vec3 dir = axisX_ * x + axisY_ * y + axisZ_;
    const float len = length(dir);
    Ray ray;
    ray.o = origin_;
    ray.d = dir / len;
    // Near and far clip planes are distances along the optical axis: with orthonormal axes
    // the local direction's z is 1 / len.
    const float zScale = orthonormal_ ? len : length(Vec3(x, y, 1.0f));
    ray.tMin = nearClip_ * zScale;
    ray.tMax = farClip_ * zScale;
    return ray;
}

}  // namespace ears
