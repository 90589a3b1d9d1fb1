// Light transport pieces of the volumetric integrator, beside the surface ones
// (surface_lighting.h): next-event estimation from a surface or medium vertex with
// transmittance through media and null boundaries, and emission found by BSDF or phase
// sampling, all under the spectral (hero-channel) MIS of media/tracking.h. Estimates are
// in pixel units: each is the path weight beta times the emitted radiance over the average
// of the rescaled path probabilities.
#pragma once

#include "core/rgb.h"
#include "core/rng.h"
#include "media/tracking.h"
#include "render/light_sampling.h"
#include "render/render_stats.h"
#include "render/shadow_roulette.h"
#include "scene/bsdf.h"
#include "scene/interaction.h"

namespace ears {

class Medium;
class PhaseFunction;
class Scene;

// A scattering vertex as next-event estimation sees it: a surface (si and bsdf set) or a
// point in a medium (phase set).
struct LightingVertex {
    Vec3 p;
    Vec3 wo;  // towards the previous vertex
    const SurfaceInteraction* si = nullptr;
    const Bsdf* bsdf = nullptr;
    BsdfQuery query;
    Vec3 woLocal;
    const PhaseFunction* phase = nullptr;
    const Medium* medium = nullptr;  // the medium the vertex lies in (surface: on wo's side)
};

// The camera sample's random numbers, tracking work, hero channel and cost.
struct TrackingScope {
    Pcg32& rng;
    TrackingWork& work;
    int hero;
    double& rays;
    RenderCounters& counters;
};

// How the path reached the point where it finds emission.
struct ArrivingPath {
    const SpectralMisPath& weights;
    bool specular;         // the last direction came from a delta lobe (or the camera)
    const Vec3& previous;  // the last real vertex, for the light-sampling pdf
};

class VolumeLighting {
public:
    VolumeLighting(const Scene& scene, bool strictNormals, LightSampling lightSampling);

    // One light sample from `v` with MIS against BSDF / phase sampling; shadow rays cross
    // null surfaces (and are attenuated by pass-through ones) with ratio-tracked,
    // spectral-MIS transmittance through every medium on the way (residual ratio tracking
    // toward delta lights, where no MIS weight reads it; docs/media.md).
    // `roulette`: how its transmittance walks roulette (ShadowRoulette).
    Rgb nextEvent(const LightingVertex& v, const SpectralMisPath& weights, TrackingScope scope,
                  const ShadowRoulette& roulette = {}) const;
    // Emission of the area light at `si`, found by a ray along `path`.
    Rgb surfaceEmission(const SurfaceInteraction& si, const ArrivingPath& path) const;
    // Infinite lights along an escaping direction `d`.
    Rgb escapedRadiance(const Vec3& d, const ArrivingPath& path) const;

private:
    const Scene& scene_;
    bool strictNormals_ = false;
    LightSampling lightSampling_ = LightSampling::Mis;
};

}  // namespace ears
