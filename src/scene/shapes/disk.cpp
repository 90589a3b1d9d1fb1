// Analytic disk (Embree user geometry): the unit disk at z = 0 under an affine to_world.
#include <cmath>

#include "core/frame.h"
#include "core/warp.h"
#include "scene/shapes/shapes.h"
#include "scene/shapes/user_geometry.h"

namespace ears {

namespace {

class Disk final : public Shape, public AnalyticGeometry {
public:
    Disk(const Transform& toWorld, bool flip) : toWorld_(toWorld), toObject_(toWorld.inverse()) {
        normal_ = normalize(toWorld.applyNormal(Vec3(0, 0, 1)));
        if (flip) normal_ = -normal_;
        area_ = kPi * length(cross(toWorld.applyVector(Vec3(1, 0, 0)),
                                   toWorld.applyVector(Vec3(0, 1, 0))));
        for (int i = 0; i < 32; ++i) {
            const float phi = kTwoPi * float(i) / 32.0f;
            // The polygon circumscribing the unit circle bounds the disk.
            const float r = 1.0f / std::cos(kPi / 32.0f);
            bounds_.expand(toWorld_.applyPoint(Vec3(r * std::cos(phi), r * std::sin(phi), 0)));
        }
    }

    unsigned addToEmbree(RTCDevice device, RTCScene scene) const override {
        return attachUserGeometry(device, scene, this);
    }

    float intersectDistance(const Vec3& o, const Vec3& d, float tMin, float tMax) const override {
        const Vec3 lo = toObject_.applyPoint(o);
        const Vec3 ld = toObject_.applyVector(d);
        if (ld.z == 0) return -1;
        const float t = -lo.z / ld.z;  // affine map: the same t parameterizes both rays
        if (!(t > tMin && t < tMax)) return -1;
        const float x = lo.x + t * ld.x, y = lo.y + t * ld.y;
        return x * x + y * y <= 1.0f ? t : -1.0f;
    }

    Bounds3 analyticBounds() const override { return bounds_; }

    void fillInteraction(const Ray& ray, float t, unsigned primId, float, float,
                         SurfaceInteraction& si) const override {
        Vec3 local = toObject_.applyPoint(ray.at(t));
        local.z = 0;
        si.p = toWorld_.applyPoint(local);
        si.t = t;
        si.ng = normal_;
        const float r = std::sqrt(local.x * local.x + local.y * local.y);
        float phi = std::atan2(local.y, local.x);
        if (phi < 0) phi += kTwoPi;
        si.uv = Vec2(r, phi * kInvTwoPi);
        const Vec3 dpdu = toWorld_.applyVector(Vec3(1, 0, 0));
        const Vec3 s = normalize(dpdu - normal_ * dot(normal_, dpdu));
        si.shading = Frame(s, cross(normal_, s), normal_);
        si.wo = -ray.d;
        si.shape = this;
        si.primId = primId;
    }

    Bounds3 bounds() const override { return bounds_; }
    float surfaceArea() const override { return area_; }
    Closure closure() const override { return Closure::Open; }

    std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const override {
        const Vec2 d2 = squareToUniformDiskConcentric(u);
        ShapeSample s;
        s.p = toWorld_.applyPoint(Vec3(d2.x, d2.y, 0));
        s.n = normal_;
        s.uv = Vec2(std::sqrt(d2.x * d2.x + d2.y * d2.y), 0);
        const Vec3 d = s.p - ref;
        const float dd = lengthSquared(d);
        const float cosLight = absDot(s.n, d) / std::sqrt(dd);
        if (!(cosLight > 0) || !(dd > 0)) return std::nullopt;
        s.pdf = dd / (cosLight * area_);
        return s;
    }

    float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const override {
        const Vec3 d = hit.p - ref;
        const float dd = lengthSquared(d);
        const float cosLight = absDot(hit.ng, d) / std::sqrt(dd);
        return cosLight > 0 ? dd / (cosLight * area_) : 0.0f;
    }

private:
    Transform toWorld_, toObject_;
    Vec3 normal_;
    float area_ = kPi;
    Bounds3 bounds_;
};

}  // namespace

ShapeRef makeDisk(const Transform& toWorld, bool flipNormals) {
    return std::make_shared<Disk>(toWorld, flipNormals);
}

}  // namespace ears
