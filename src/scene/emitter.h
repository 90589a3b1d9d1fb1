// Emitter interface: area lights (attached to shapes), point, spot, directional, and
// infinite (constant, envmap). Sampling is in solid angle at a reference point.
#pragma once

#include <memory>
#include <optional>

#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

class Shape;
struct SurfaceInteraction;

struct EmitterSample {
    Vec3 wi;         // unit direction from the reference point towards the light
    float dist = 0;  // distance to the sampled point (kInfinity for infinite/directional)
    Vec3 p;          // sampled position (undefined for infinite/directional lights)
    Vec3 n;          // the light surface's normal at p; zero for lights without a surface
    Rgb radiance;    // Le arriving along -wi at the reference point (not divided by pdf)
    float pdf = 0;   // solid-angle density at the reference point; 1 for delta lights
    bool delta = false;
};

class Emitter {
public:
    virtual ~Emitter() = default;

    // Called once after the scene is built: infinite and directional lights need the
    // scene's bounding sphere.
    virtual void preprocess(const Vec3& sceneCenter, float sceneRadius) {
        (void)sceneCenter;
        (void)sceneRadius;
    }

    virtual std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const = 0;

    // Solid-angle density of sample() at `ref` for a ray hitting this (area) emitter at `hit`.
    virtual float pdfSurface(const Vec3& ref, const SurfaceInteraction& hit) const {
        (void)ref;
        (void)hit;
        return 0;
    }
    // Radiance leaving an area emitter's surface at `hit` in world direction `w`.
    virtual Rgb radianceSurface(const SurfaceInteraction& hit, const Vec3& w) const {
        (void)hit;
        (void)w;
        return {};
    }

    // Infinite lights: for a ray of direction d that escapes the scene, the radiance
    // arriving back along it, and the solid-angle density of sample() returning wi == d.
    virtual Rgb radianceEscaped(const Vec3& d) const {
        (void)d;
        return {};
    }
    virtual float pdfEscaped(const Vec3& ref, const Vec3& d) const {
        (void)ref;
        (void)d;
        return 0;
    }

    virtual bool isDelta() const { return false; }     // point, spot, directional
    virtual bool isInfinite() const { return false; }  // constant, envmap
    // Approximate emitted power, for choosing among lights.
    virtual float power() const = 0;

    // Area lights are bound to their shape by the scene builder.
    virtual void setShape(const Shape* shape) { (void)shape; }
};

using EmitterRef = std::shared_ptr<Emitter>;

}  // namespace ears
