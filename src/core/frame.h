// Orthonormal frame around a normal, for converting to and from local shading space
// (z is the normal).
#pragma once

#include <cmath>

#include "core/vec.h"

namespace ears {

struct Frame {
    Vec3 s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};

    Frame() = default;
    Frame(const Vec3& s_, const Vec3& t_, const Vec3& n_) : s(s_), t(t_), n(n_) {}

    // Branchless construction of Duff et al. 2017 ("Building an orthonormal basis, revisited").
    static Frame fromNormal(const Vec3& n) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        return Frame(Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x),
                     Vec3(b, sign + n.y * n.y * a, -n.y), n);
    }

    Vec3 toLocal(const Vec3& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    Vec3 toWorld(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

// Spherical helpers in a local frame.
inline float cosTheta(const Vec3& w) { return w.z; }
inline float absCosTheta(const Vec3& w) { return std::fabs(w.z); }
inline float cos2Theta(const Vec3& w) { return w.z * w.z; }
inline float sin2Theta(const Vec3& w) { return std::fmax(0.0f, 1.0f - w.z * w.z); }
inline float tan2Theta(const Vec3& w) { return sin2Theta(w) / cos2Theta(w); }
inline bool sameHemisphere(const Vec3& a, const Vec3& b) { return a.z * b.z > 0; }

}  // namespace ears
