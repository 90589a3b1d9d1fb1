// Light transport pieces shared by the surface integrators: tracing through index-matched
// (null) surfaces, next-event estimation with MIS, and MIS-weighted emission found by
// BSDF sampling.
#pragma once

#include "core/rgb.h"
#include "core/rng.h"
#include "render/light_sampling.h"
#include "render/render_stats.h"
#include "render/shadow_roulette.h"
#include "scene/bsdf.h"
#include "scene/interaction.h"
#include "scene/shadow_ray.h"

namespace ears {

class Scene;

class SurfaceLighting {
public:
    SurfaceLighting(const Scene& scene, bool strictNormals,
                    LightSampling lightSampling = LightSampling::Mis);

    // Closest hit that is not a pure null (index-matched, non-emitting) surface. Each
    // extra segment through a null surface is counted as a continuation ray.
    bool traceThroughNull(Ray ray, SurfaceInteraction& si, double& rays,
                          RenderCounters& counters) const;
    // True when nothing but null surfaces lies between `from` and the light sample.
    bool visible(const SurfaceInteraction& from, const ShadowTarget& target, double& rays,
                 RenderCounters& counters) const;

    // One light sample at si with MIS against BSDF sampling; returns f * Le * w / pdf.
    // `roulette`: its pixel-relative roulette before the shadow ray is traced, with
    // relativeScale the per-channel factor that turns the returned estimate into a fraction
    // of the pixel estimate (the path's weight over the pixel estimate).
    Rgb nextEvent(const SurfaceInteraction& si, const Bsdf& bsdf, const BsdfQuery& query,
                  const Vec3& woLocal, Pcg32& rng, double& rays, RenderCounters& counters,
                  const ShadowRoulette& roulette = {}) const;

    // Radiance of infinite lights along an escaping direction, without MIS (camera rays).
    Rgb escapedRadiance(const Vec3& d) const;
    // Same, weighted against light sampling from `from` when `useMis` (a non-delta sample).
    Rgb escapedRadianceMis(const Vec3& from, const Vec3& d, float bsdfPdf, bool useMis) const;
    // Emission of the area light hit at `hit`, weighted against light sampling when `useMis`.
    Rgb hitRadianceMis(const Vec3& from, const SurfaceInteraction& hit, float bsdfPdf,
                       bool useMis) const;

private:
    const Scene& scene_;
    bool hasNull_ = false;
    bool strictNormals_ = false;
    LightSampling lightSampling_ = LightSampling::Mis;
};

}  // namespace ears
