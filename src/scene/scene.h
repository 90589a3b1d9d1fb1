// A loaded scene: shapes on one Embree scene, emitters with a selection distribution,
// the camera and the settings the file asked for.
#pragma once

#include <embree3/rtcore.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "core/distribution.h"
#include "scene/camera.h"
#include "scene/emitter.h"
#include "scene/settings.h"
#include "scene/shape.h"
#include "scene/surface_free_box.h"

namespace ears {

class Medium;

class Scene {
public:
    Scene();
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    // --- filled by the loader ---
    std::string sourceFile;
    std::vector<ShapeRef> shapes;
    std::vector<EmitterRef> emitters;  // every emitter, area lights included
    std::vector<std::shared_ptr<const Medium>> media;
    CameraDesc cameraDesc;
    const Medium* cameraMedium = nullptr;
    FilmSettings film;
    SamplerSettings sampler;
    IntegratorSettings integrator;

    // Builds the Embree scene, binds area lights to shapes and prepares light sampling.
    // Call once after loading (the loader does).
    void build();

    // Closest hit along the ray within [tMin, tMax].
    bool intersect(const Ray& ray, SurfaceInteraction& si) const;
    // Any hit strictly before tMax.
    bool occluded(const Ray& ray) const;

    // The Embree scene itself, for benchmarks that time raw traversal.
    RTCScene embreeScene() const { return rtcScene_; }

    const Camera& camera() const { return camera_; }
    const Bounds3& bounds() const { return bounds_; }
    bool hasMedia() const { return !media.empty(); }
    // Where medium scattering can happen: the union over the media of the region each can
    // fill (inside the shapes that bound it, within its own grid bounds; the scene's
    // bounds with the camera when it is the camera's medium or some shape's exterior).
    // Invalid without media.
    const Bounds3& mediaBounds() const { return mediaBounds_; }

    // How far a ray travelling in `medium` can be followed before it may meet a surface,
    // known without a scene query: to where it leaves the medium's box, when no surface
    // enters that box and the ray starts in it (at most ray.tMax); ray.tMin otherwise. For
    // a medium only inside its boundaries the box is their bounds where no surface enters
    // those, else the grid's bounds clipped to them; the grid's bounds for other media
    // (Scene::build). A walk that ends in a collision before the box's exit needs no query.
    float surfaceFreeEnd(const Medium* medium, const Ray& ray) const {
        for (const SurfaceFreeBox& free : surfaceFreeBoxes_) {
            if (free.medium != medium) continue;
            const Bounds3& box = free.box;
            if (!box.contains(ray.o)) return ray.tMin;
            float t = ray.tMax;
            for (int a = 0; a < 3; ++a) {
                if (ray.d[a] > 0.0f) t = std::min(t, (box.hi[a] - ray.o[a]) / ray.d[a]);
                if (ray.d[a] < 0.0f) t = std::min(t, (box.lo[a] - ray.o[a]) / ray.d[a]);
            }
            return std::max(t, ray.tMin);
        }
        return ray.tMin;
    }
    // The media with such a box.
    size_t surfaceFreeMedia() const { return surfaceFreeBoxes_.size(); }
    // The box of `medium` when its faces are the medium's whole boundary (a ray that walked
    // to the box's exit crosses into SurfaceFreeBox::outside there); null otherwise.
    const SurfaceFreeBox* boundaryBox(const Medium* medium) const {
        for (const SurfaceFreeBox& free : surfaceFreeBoxes_)
            if (free.medium == medium) return free.exitCrossesBoundary ? &free : nullptr;
        return nullptr;
    }
    // build() finds the boxes; off, every segment queries the scene first (for tests that
    // compare renders with and without them).
    void useSurfaceFreeBoxes(bool use);

    // Light selection (proportional to a per-light weight, see scene.cpp).
    const Emitter* sampleEmitter(float u, float* pmf) const;
    float emitterPmf(const Emitter* emitter) const;
    const std::vector<const Emitter*>& infiniteEmitters() const { return infinite_; }
    size_t emitterCount() const { return lights_.size(); }
    // True if some surface has a `null` BSDF: shadow rays must then pass through them.
    bool hasNullSurfaces() const { return hasNullSurfaces_; }
    // True if no surface has a pass-through lobe (null, mask, thindielectric): every hit
    // then blocks a shadow ray, and an any-hit query is the whole visibility test.
    bool surfacesBlockShadowRays() const { return surfacesBlockShadowRays_; }

private:
    void warnAboutOverlappingMedia() const;
    void warnAboutOpenMediumBoundaries() const;
    Bounds3 computeMediaBounds(const Bounds3& withCamera) const;
    void findSurfaceFreeBoxes();
    bool boundaryIsBox(const Medium* medium, const Bounds3& box, float tolerance,
                       const Medium** outside) const;

    RTCDevice device_ = nullptr;
    RTCScene rtcScene_ = nullptr;
    std::vector<const Shape*> shapeByGeomId_;
    std::vector<const Emitter*> lights_;
    std::vector<const Emitter*> infinite_;
    std::vector<float> lightPmf_;
    Distribution1D lightDistribution_;
    Camera camera_;
    Bounds3 bounds_;
    Bounds3 mediaBounds_;
    // Per grid medium whose box no surface enters: the box (surfaceFreeEnd).
    std::vector<SurfaceFreeBox> surfaceFreeBoxes_;
    bool hasNullSurfaces_ = false;
    bool surfacesBlockShadowRays_ = true;
};

}  // namespace ears
