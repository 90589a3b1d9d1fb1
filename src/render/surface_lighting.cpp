#include "render/surface_lighting.h"

#include <cmath>

#include "core/math.h"
#include "rrs/vertex_context.h"
#include "scene/scene.h"

namespace ears {

namespace {
// Null surfaces crossed by one segment before giving up (a guard against degenerate
// stacks of coincident index-matched surfaces).
constexpr int kMaxNullCrossings = 256;
}  // namespace

SurfaceLighting::SurfaceLighting(const Scene& scene, bool strictNormals,
                                 LightSampling lightSampling)
    : scene_(scene),
      hasNull_(scene.hasNullSurfaces()),
      strictNormals_(strictNormals),
      lightSampling_(lightSampling) {}

bool SurfaceLighting::traceThroughNull(Ray ray, SurfaceInteraction& si, double& rays,
                                       RenderCounters& counters) const {
    for (int crossing = 0; crossing < kMaxNullCrossings; ++crossing) {
        if (!scene_.intersect(ray, si)) return false;
        if (!hasNull_ || !si.shape->bsdf->isNull() || si.shape->emitter) return true;
        const float remaining = ray.tMax - si.t;
        ray.o = si.spawnOrigin(ray.d);
        ray.tMin = 0;
        ray.tMax = remaining;
        chargeRay(RayKind::Continuation, rays, counters);
    }
    return false;
}

bool SurfaceLighting::visible(const SurfaceInteraction& from, const ShadowTarget& target,
                              double& rays, RenderCounters& counters) const {
    Ray ray = target.from(from);
    if (!hasNull_) return !scene_.occluded(ray);
    SurfaceInteraction si;
    for (int crossing = 0; crossing < kMaxNullCrossings; ++crossing) {
        if (!scene_.intersect(ray, si)) return true;
        if (!si.shape->bsdf->isNull()) return false;
        ray = target.from(si);
        chargeRay(RayKind::Shadow, rays, counters);
    }
    return false;
}

Rgb SurfaceLighting::nextEvent(const SurfaceInteraction& si, const Bsdf& bsdf,
                               const BsdfQuery& query, const Vec3& woLocal, Pcg32& rng,
                               double& rays, RenderCounters& counters,
                               const ShadowRoulette& roulette) const {
    // Random numbers are drawn even when there is no light, so that the sample stream
    // of a vertex has a fixed layout.
    const float uLight = rng.nextFloat();
    const Vec2 uPoint = rng.next2D();
    float pmf = 0;
    const Emitter* emitter = scene_.sampleEmitter(uLight, &pmf);
    if (!emitter) return {};
    // The shadow ray is counted even when the sample is rejected: the EARS cost model
    // charges one light sample per continuation.
    chargeRay(RayKind::Shadow, rays, counters);
    const std::optional<EmitterSample> es = emitter->sample(si.p, uPoint);
    if (!es || !(es->pdf > 0) || es->radiance.isBlack()) return {};
    if (!es->delta && lightSampling_ == LightSampling::ScatterOnly) return {};
    const Vec3 wiLocal = si.shading.toLocal(es->wi);
    if (strictNormals_ && dot(es->wi, si.ng) * wiLocal.z <= 0) return {};
    const Rgb f = bsdf.eval(query, woLocal, wiLocal);
    if (f.isBlack()) return {};
    const float lightPdf = es->pdf * pmf;
    const auto contribution = [&]() {
        float weight = 1.0f;
        if (!es->delta)
            weight = lightSampleWeight(lightSampling_,
                                       powerHeuristic(lightPdf, bsdf.pdf(query, woLocal, wiLocal)));
        return f * es->radiance * (weight / lightPdf);
    };
    // Without the pixel-relative roulette the MIS weight waits for a visible light sample
    // (the BSDF pdf is not evaluated for occluded ones).
    if (!(roulette.edge > 0))
        return visible(si, ShadowTarget(*es), rays, counters) ? contribution() : Rgb();
    // Worth less than the edge relative to the pixel: rouletted before it is traced.
    const Rgb unoccluded = contribution();
    const float survival =
        lightSampleSurvivalWeight(roulette, (unoccluded * roulette.relativeScale).average(), rng);
    if (survival == 0) {
        counters.kinds[size_t(VertexKind::Surface)].lightSamplesRouletted++;
        return {};
    }
    if (!visible(si, ShadowTarget(*es), rays, counters)) return {};
    return unoccluded * survival;
}

Rgb SurfaceLighting::escapedRadiance(const Vec3& d) const {
    Rgb L;
    for (const Emitter* e : scene_.infiniteEmitters()) L += e->radianceEscaped(d);
    return L;
}

Rgb SurfaceLighting::escapedRadianceMis(const Vec3& from, const Vec3& d, float bsdfPdf,
                                        bool useMis) const {
    Rgb L;
    for (const Emitter* e : scene_.infiniteEmitters()) {
        const Rgb Le = e->radianceEscaped(d);
        if (Le.isBlack()) continue;
        const float w =
            useMis ? scatterSampleWeight(
                         lightSampling_,
                         powerHeuristic(bsdfPdf, scene_.emitterPmf(e) * e->pdfEscaped(from, d)))
                   : 1.0f;
        L += Le * w;
    }
    return L;
}

Rgb SurfaceLighting::hitRadianceMis(const Vec3& from, const SurfaceInteraction& hit, float bsdfPdf,
                                    bool useMis) const {
    const Emitter* e = hit.shape->emitter.get();
    const Rgb Le = e->radianceSurface(hit, hit.wo);
    if (Le.isBlack() || !useMis) return Le;
    const float lightPdf = scene_.emitterPmf(e) * e->pdfSurface(from, hit);
    return Le * scatterSampleWeight(lightSampling_, powerHeuristic(bsdfPdf, lightPdf));
}

}  // namespace ears
