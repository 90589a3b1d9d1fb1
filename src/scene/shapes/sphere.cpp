// Analytic sphere (Embree user geometry) with solid-angle (cone) sampling from outside.
#include <cmath>
#include <stdexcept>

#include "core/frame.h"
#include "core/warp.h"
#include "scene/shapes/shapes.h"
#include "scene/shapes/user_geometry.h"

namespace ears {

namespace {

class Sphere final : public Shape, public AnalyticGeometry {
public:
    Sphere(const Vec3& center, float radius, const Transform& toWorld, bool flip) : flip_(flip) {
        center_ = toWorld.applyPoint(center);
        // Mitsuba allows a uniform scale in to_world: the radius scales with it.
        radius_ = radius * length(toWorld.applyVector(Vec3(1, 0, 0)));
        // Object frame for uv: rotation part of to_world without scale.
        objectFrame_ = Frame(normalize(toWorld.applyVector(Vec3(1, 0, 0))),
                             normalize(toWorld.applyVector(Vec3(0, 1, 0))),
                             normalize(toWorld.applyVector(Vec3(0, 0, 1))));
        if (!(radius_ > 0) || !std::isfinite(radius_))
            throw std::runtime_error("sphere radius must be positive");
    }

    unsigned addToEmbree(RTCDevice device, RTCScene scene) const override {
        return attachUserGeometry(device, scene, this);
    }

    float intersectDistance(const Vec3& o, const Vec3& d, float tMin, float tMax) const override {
        // Haines et al. 2019 ("Precision improvements for ray/sphere intersection"):
        // the discriminant from the perpendicular distance avoids cancellation.
        const double fx = double(o.x) - center_.x, fy = double(o.y) - center_.y,
                     fz = double(o.z) - center_.z;
        const double dx = d.x, dy = d.y, dz = d.z;
        const double a = dx * dx + dy * dy + dz * dz;
        const double b = -(fx * dx + fy * dy + fz * dz);
        const double lx = fx + b / a * dx, ly = fy + b / a * dy, lz = fz + b / a * dz;
        const double r2 = double(radius_) * radius_;
        const double disc = a * (r2 - (lx * lx + ly * ly + lz * lz));
        if (disc < 0) return -1;
        const double c = fx * fx + fy * fy + fz * fz - r2;
        const double q = b + std::copysign(std::sqrt(disc), b);
        double t0 = q != 0 ? c / q : 0.0;
        double t1 = q / a;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > tMin && t0 < tMax) return float(t0);
        if (t1 > tMin && t1 < tMax) return float(t1);
        return -1;
    }

    Bounds3 analyticBounds() const override { return bounds(); }

    void fillInteraction(const Ray& ray, float t, unsigned primId, float, float,
                         SurfaceInteraction& si) const override {
        const Vec3 local = normalize(ray.at(t) - center_);
        si.p = center_ + local * radius_;  // reprojected onto the surface
        si.t = t;
        const Vec3 n = flip_ ? -local : local;
        si.ng = n;
        const Vec3 obj = objectFrame_.toLocal(local);
        float phi = std::atan2(obj.y, obj.x);
        if (phi < 0) phi += kTwoPi;
        si.uv = Vec2(phi * kInvTwoPi, safeAcos(obj.z) * kInvPi);
        const Vec3 dpdu = objectFrame_.toWorld(Vec3(-obj.y, obj.x, 0));
        const Vec3 s = dpdu - n * dot(n, dpdu);
        si.shading = lengthSquared(s) > 1e-12f ? Frame(normalize(s), cross(n, normalize(s)), n)
                                               : Frame::fromNormal(n);
        si.wo = -ray.d;
        si.shape = this;
        si.primId = primId;
    }

    Bounds3 bounds() const override {
        Bounds3 b;
        b.expand(center_ - Vec3(radius_));
        b.expand(center_ + Vec3(radius_));
        return b;
    }
    float surfaceArea() const override { return 4.0f * kPi * radius_ * radius_; }
    Closure closure() const override { return Closure::Closed; }

    std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const override {
        const Vec3 toCenter = center_ - ref;
        const float dist2 = lengthSquared(toCenter);
        const float r2 = radius_ * radius_;
        ShapeSample s;
        if (dist2 <= r2 * 1.0001f) {
            // Inside (or on) the sphere: uniform area sampling.
            const Vec3 local = squareToUniformSphere(u);
            s.p = center_ + local * radius_;
            s.n = flip_ ? -local : local;
            const Vec3 d = s.p - ref;
            const float dd = lengthSquared(d);
            const float cosLight = absDot(s.n, d) / std::sqrt(dd);
            if (!(cosLight > 0) || !(dd > 0)) return std::nullopt;
            s.pdf = dd / (cosLight * surfaceArea());
            return s;
        }
        // Outside: uniform over the cone of directions subtended by the sphere.
        const float sin2Max = r2 / dist2;
        const float cosMax = safeSqrt(1.0f - sin2Max);
        const float oneMinusCosMax =
            sin2Max / (1.0f + cosMax);  // no cancellation for small spheres
        const float dist = std::sqrt(dist2);
        const Frame frame = Frame::fromNormal(toCenter / dist);
        const float cosTheta = 1.0f - u.x * oneMinusCosMax;
        const float sinTheta = safeSqrt(1.0f - cosTheta * cosTheta);
        const float phi = kTwoPi * u.y;
        const Vec3 w =
            frame.toWorld(Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta));
        float t = intersectDistance(ref, w, 0.0f, kInfinity);
        if (t < 0) t = dist * cosTheta;  // grazing direction: take the tangent point
        const Vec3 local = normalize(ref + w * t - center_);
        s.p = center_ + local * radius_;
        s.n = flip_ ? -local : local;
        s.pdf = 1.0f / (kTwoPi * oneMinusCosMax);
        return s;
    }

    float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const override {
        const float dist2 = lengthSquared(center_ - ref);
        const float r2 = radius_ * radius_;
        if (dist2 <= r2 * 1.0001f) {
            const Vec3 d = hit.p - ref;
            const float dd = lengthSquared(d);
            const float cosLight = absDot(hit.ng, d) / std::sqrt(dd);
            return cosLight > 0 ? dd / (cosLight * surfaceArea()) : 0.0f;
        }
        const float sin2Max = r2 / dist2;
        const float oneMinusCosMax = sin2Max / (1.0f + safeSqrt(1.0f - sin2Max));
        return 1.0f / (kTwoPi * oneMinusCosMax);
    }

private:
    Vec3 center_;
    float radius_ = 1;
    Frame objectFrame_;
    bool flip_;
};

}  // namespace

ShapeRef makeSphere(const Vec3& center, float radius, const Transform& toWorld, bool flipNormals) {
    return std::make_shared<Sphere>(center, radius, toWorld, flipNormals);
}

}  // namespace ears
