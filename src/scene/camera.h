// Mitsuba's `perspective` sensor: a pinhole camera looking down +z of its to_world frame.
#pragma once

#include <string>

#include "core/transform.h"
#include "core/vec.h"

namespace ears {

class Medium;

enum class FovAxis { X, Y, Diagonal, Smaller, Larger };

struct CameraDesc {
    Transform toWorld;
    float fovDegrees = 39.3077f;
    FovAxis fovAxis = FovAxis::X;
    float nearClip = 1e-2f;
    float farClip = 1e4f;
};

class Camera {
public:
    Camera() = default;
    // width/height are the full film size (crop windows address pixels inside it).
    Camera(const CameraDesc& desc, int width, int height);

    // Primary ray through continuous film position (x, y) in pixels, (0,0) the top-left
    // corner. The origin is moved to the near clip plane as Mitsuba does.
    Ray generateRay(Vec2 filmPos) const;
    Vec3 position() const { return origin_; }

    const Medium* medium = nullptr;  // the medium the camera sits in

private:
    Transform toWorld_;
    Vec3 origin_;
    Vec3 axisX_, axisY_, axisZ_;  // camera basis in world space (float: one ray per sample)
    bool orthonormal_ = true;
    float tanHalfX_ = 1, tanHalfY_ = 1;
    int width_ = 1, height_ = 1;
    float nearClip_ = 0, farClip_ = kInfinity;
};

}  // namespace ears
