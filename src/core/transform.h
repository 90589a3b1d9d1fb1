// 4x4 affine/projective transforms, composed in Mitsuba's order (each new
// operation is applied after the ones already in the transform).
#pragma once

#include <array>

#include "core/vec.h"

namespace ears {

struct Matrix4 {
    std::array<std::array<double, 4>, 4> m{};  // row-major, m[row][col]

    static Matrix4 identity();
    Matrix4 operator*(const Matrix4& o) const;
    Matrix4 inverse() const;  // throws std::runtime_error when singular
    Matrix4 transposed() const;
};

class Transform {
public:
    Transform() : matrix_(Matrix4::identity()), inverse_(Matrix4::identity()) {}
    explicit Transform(const Matrix4& m);
    Transform(const Matrix4& m, const Matrix4& inv) : matrix_(m), inverse_(inv) {}

    static Transform translate(const Vec3& t);
    static Transform scale(const Vec3& s);
    static Transform rotate(const Vec3& axis, float angleDegrees);
    // Camera-to-world transform of Mitsuba's lookat: +z looks at the target, +y is up.
    static Transform lookAt(const Vec3& origin, const Vec3& target, const Vec3& up);
    static Transform perspective(float fovDegrees, float nearClip, float farClip);

    // this * other: apply `other` first, then this.
    Transform operator*(const Transform& other) const;
    Transform inverse() const { return Transform(inverse_, matrix_); }

    Vec3 applyPoint(const Vec3& p) const;
    Vec3 applyVector(const Vec3& v) const;
    // Normals transform with the inverse transpose; the result is not normalized.
    Vec3 applyNormal(const Vec3& n) const;

    const Matrix4& matrix() const { return matrix_; }
    const Matrix4& inverseMatrix() const { return inverse_; }
    bool isIdentity() const;
    // True when the linear part flips orientation (negative determinant).
    bool flipsHandedness() const;

private:
    Matrix4 matrix_;
    Matrix4 inverse_;
};

}  // namespace ears
