#include "core/transform.h"

#include <cmath>
#include <stdexcept>

namespace ears {

Matrix4 Matrix4::identity() {
    Matrix4 r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = 1.0;
    return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += m[i][k] * o.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

Matrix4 Matrix4::transposed() const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
    return r;
}

Matrix4 Matrix4::inverse() const {
    // Gauss-Jordan elimination with partial pivoting, in double precision.
    Matrix4 a = *this;
    Matrix4 inv = identity();
    for (int col = 0; col < 4; ++col) {
        int pivot = col;
        for (int row = col + 1; row < 4; ++row)
            if (std::fabs(a.m[row][col]) > std::fabs(a.m[pivot][col])) pivot = row;
        if (std::fabs(a.m[pivot][col]) < 1e-300) throw std::runtime_error("singular matrix");
        std::swap(a.m[col], a.m[pivot]);
        std::swap(inv.m[col], inv.m[pivot]);
        const double scale = 1.0 / a.m[col][col];
        for (int j = 0; j < 4; ++j) {
            a.m[col][j] *= scale;
            inv.m[col][j] *= scale;
        }
        for (int row = 0; row < 4; ++row) {
            if (row == col) continue;
            const double f = a.m[row][col];
            if (f == 0) continue;
            for (int j = 0; j < 4; ++j) {
                a.m[row][j] -= f * a.m[col][j];
                inv.m[row][j] -= f * inv.m[col][j];
            }
        }
    }
    return inv;
}

Transform::Transform(const Matrix4& m) : matrix_(m), inverse_(m.inverse()) {}

Transform Transform::translate(const Vec3& t) {
    Matrix4 m = Matrix4::identity();
    m.m[0][3] = t.x;
    m.m[1][3] = t.y;
    m.m[2][3] = t.z;
    Matrix4 inv = Matrix4::identity();
    inv.m[0][3] = -t.x;
    inv.m[1][3] = -t.y;
    inv.m[2][3] = -t.z;
    return Transform(m, inv);
}

Transform Transform::scale(const Vec3& s) {
    Matrix4 m = Matrix4::identity();
    m.m[0][0] = s.x;
    m.m[1][1] = s.y;
    m.m[2][2] = s.z;
    return Transform(m);
}

Transform Transform::rotate(const Vec3& axisIn, float angleDegrees) {
    // Rodrigues' rotation matrix (right-handed, counter-clockwise about the axis).
    const double len = std::sqrt(double(axisIn.x) * axisIn.x + double(axisIn.y) * axisIn.y +
                                 double(axisIn.z) * axisIn.z);
    const double x = axisIn.x / len, y = axisIn.y / len, z = axisIn.z / len;
    const double theta = double(angleDegrees) * 3.14159265358979323846 / 180.0;
    const double s = std::sin(theta), c = std::cos(theta), t = 1.0 - c;
    Matrix4 m = Matrix4::identity();
    m.m[0][0] = x * x * t + c;
    m.m[0][1] = x * y * t - z * s;
    m.m[0][2] = x * z * t + y * s;
    m.m[1][0] = y * x * t + z * s;
    m.m[1][1] = y * y * t + c;
    m.m[1][2] = y * z * t - x * s;
    m.m[2][0] = z * x * t - y * s;
    m.m[2][1] = z * y * t + x * s;
    m.m[2][2] = z * z * t + c;
    return Transform(m, m.transposed());
}

Transform Transform::lookAt(const Vec3& origin, const Vec3& target, const Vec3& up) {
    const Vec3 dir = normalize(target - origin);
    const Vec3 left = normalize(cross(normalize(up), dir));
    const Vec3 newUp = cross(dir, left);
    Matrix4 m = Matrix4::identity();
    const Vec3 cols[4] = {left, newUp, dir, origin};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) m.m[r][c] = cols[c][r];
    return Transform(m);
}

Transform Transform::perspective(float fovDegrees, float nearClip, float farClip) {
    // Maps camera space to [-1,1]^2 x [0,1] (Mitsuba's convention: depth in [0,1]).
    const double recip = 1.0 / (double(farClip) - nearClip);
    const double cot = 1.0 / std::tan(double(fovDegrees) * 3.14159265358979323846 / 360.0);
    Matrix4 m;
    m.m[0][0] = cot;
    m.m[1][1] = cot;
    m.m[2][2] = farClip * recip;
    m.m[2][3] = -double(nearClip) * farClip * recip;
    m.m[3][2] = 1.0;
    return Transform(m);
}

Transform Transform::operator*(const Transform& o) const {
    return Transform(matrix_ * o.matrix_, o.inverse_ * inverse_);
}

Vec3 Transform::applyPoint(const Vec3& p) const {
    const auto& a = matrix_.m;
    const double x = a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3];
    const double y = a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3];
    const double z = a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3];
    const double w = a[3][0] * p.x + a[3][1] * p.y + a[3][2] * p.z + a[3][3];
    const double iw = w != 0 ? 1.0 / w : 1.0;
    return {float(x * iw), float(y * iw), float(z * iw)};
}

Vec3 Transform::applyVector(const Vec3& v) const {
    const auto& a = matrix_.m;
    return {float(a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z),
            float(a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z),
            float(a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z)};
}

Vec3 Transform::applyNormal(const Vec3& n) const {
    const auto& a = inverse_.m;  // transpose of the inverse
    return {float(a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z),
            float(a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z),
            float(a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z)};
}

bool Transform::isIdentity() const {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (matrix_.m[i][j] != (i == j ? 1.0 : 0.0)) return false;
    return true;
}

bool Transform::flipsHandedness() const {
    const auto& a = matrix_.m;
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    return det < 0;
}

}  // namespace ears
