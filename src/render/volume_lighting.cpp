#include "render/volume_lighting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "media/medium.h"
#include "media/medium_dispatch.h"
#include "media/phase_function.h"
#include "rrs/vertex_context.h"
#include "scene/medium_boundary.h"
#include "scene/scene.h"
#include "scene/shadow_ray.h"

namespace ears {

namespace {
// Surfaces a shadow ray may cross before it is given up (degenerate stacks of coincident
// boundaries).
constexpr int kMaxShadowCrossings = 256;
}  // namespace

VolumeLighting::VolumeLighting(const Scene& scene, bool strictNormals, LightSampling lightSampling)
    : scene_(scene), strictNormals_(strictNormals), lightSampling_(lightSampling) {}

Rgb VolumeLighting::nextEvent(const LightingVertex& v, const SpectralMisPath& weights,
                              TrackingScope scope, const ShadowRoulette& roulette) const {
    // Random numbers are drawn even when there is no light: the sample stream of a vertex
    // has a fixed layout.
    const float uLight = scope.rng.nextFloat();
    const Vec2 uPoint = scope.rng.next2D();
    float pmf = 0;
    const Emitter* emitter = scene_.sampleEmitter(uLight, &pmf);
    if (!emitter) return {};
    // Charged even when the sample is rejected: one light sample per continuation.
    chargeRay(RayKind::Shadow, scope.rays, scope.counters);
    const std::optional<EmitterSample> es = emitter->sample(v.p, uPoint);
    if (!es || !(es->pdf > 0) || es->radiance.isBlack()) return {};
    if (!es->delta && lightSampling_ == LightSampling::ScatterOnly) return {};

    Rgb f;
    float scatterPdf = 0;
    const Medium* medium = v.medium;
    const ShadowTarget target(*es);
    Ray ray = v.si ? target.from(*v.si) : target.from(v.p);
    if (v.si) {
        const Vec3 wiLocal = v.si->shading.toLocal(es->wi);
        if (strictNormals_ && dot(es->wi, v.si->ng) * wiLocal.z <= 0) return {};
        f = v.bsdf->eval(v.query, v.woLocal, wiLocal);
        scatterPdf = v.bsdf->pdf(v.query, v.woLocal, wiLocal);
        medium = mediumAfterCrossing(*v.si, es->wi, v.medium);
    } else {
        f = Rgb(v.phase->eval(v.wo, es->wi));
        scatterPdf = v.phase->pdf(v.wo, es->wi);
    }
    if (f.isBlack()) return {};

    // Toward a delta light (or with light sampling alone) no MIS weight reads the shadow
    // ray's null collisions, so residual ratio tracking, which needs fewer density lookups
    // where a majorant cell's minimum is a good part of its maximum and none in homogeneous
    // media, estimates the transmittance of every channel (media/tracking.h); rU and rL stay
    // 1. Otherwise the spectral-MIS walk supplies them for the weights.
    const bool lightOnly = es->delta || lightSampling_ == LightSampling::EmitterOnly;
    SpectralTransmittance T;
    const float lightPdf = es->pdf * pmf;
    // Relative to the pixel (learning methods): what the light sample would contribute
    // through an empty medium, as a fraction of the pixel estimate, channel-averaged as
    // ADRRS averages its r.
    float relativeUnoccluded = 0;
    if (roulette.edge > 0) {
        const Rgb rL = weights.rU * lightPdf, rU = weights.rU * scatterPdf;
        const float denom = lightOnly ? rL.average() : (rL + rU).average();
        if (denom > 0)
            relativeUnoccluded =
                (weights.beta * f * es->radiance * roulette.relativeScale).average() / denom;
        // Worth less than the edge before any tracking: rouletted before it is traced (a ray,
        // and any walk, saved), the survivor's estimate starting at 1 / q.
        const float survival = lightSampleSurvivalWeight(roulette, relativeUnoccluded, scope.rng);
        if (survival == 0) {
            scope.counters.kinds[size_t(v.si ? VertexKind::Surface : VertexKind::Medium)]
                .lightSamplesRouletted++;
            return {};
        }
        T.Tray = Rgb(survival);
    }
    const auto trackSegment = [&](const Medium& m, const Ray& r, float tStart, float tEnd) {
        const uint64_t lookupsBefore = scope.work.collisions;
        // Each walk starts afresh at estimate 1 (1/2 under spectral MIS), so the fraction of
        // the contribution the walks before it kept scales its threshold. A homogeneous
        // medium's closed form has no lookups to save: it keeps the fixed threshold.
        TransmittanceRoulette walkRoulette{kShadowRouletteThreshold};
        if (roulette.edge > 0 && !m.isHomogeneous()) {
            const float kept =
                lightOnly ? T.Tray.maxValue()
                          : 2 * T.Tray.maxValue() / std::max(1e-30f, (T.rL + T.rU).average());
            walkRoulette.threshold =
                shadowWalkThreshold(roulette, relativeUnoccluded, kept, lightOnly ? 1.0f : 0.5f);
        }
        if (lightOnly) {
            T.Tray *= visitMedium(m, [&](const auto& concrete) {
                return residualRatioTransmittance(concrete, r, tStart, tEnd, scope.rng, scope.work,
                                                  walkRoulette);
            });
        } else {
            const SpectralTransmittance seg = visitMedium(m, [&](const auto& concrete) {
                return spectralMisTransmittance(concrete, r, tStart, tEnd, scope.hero, scope.rng,
                                                scope.work, walkRoulette);
            });
            T.Tray *= seg.Tray;
            T.rU *= seg.rU;
            T.rL *= seg.rL;
        }
        scope.counters.shadowLookups += scope.work.collisions - lookupsBefore;
    };
    // From inside a medium box that no surface enters, the walk to the box's exit comes
    // first (Scene::surfaceFreeEnd): where it ends the estimate, no scene query is made.
    // The first segment's walk then goes on from the exit, unless the segment ends on the
    // box's face; where the box's faces are the medium's boundary, the ray crosses there.
    float restFrom = ray.tMin, restSlack = 0;
    bool onlyBlockersLeft = scene_.surfacesBlockShadowRays();
    if (medium && medium->kind() == MediumKind::Grid && scene_.surfaceFreeMedia() > 0) {
        // Out of line, to keep the light sample's code as small as it is without such boxes.
        const bool ended = [&]() __attribute__((noinline)) {
            const float tFree = scene_.surfaceFreeEnd(medium, ray);
            if (!(tFree > ray.tMin)) return false;
            trackSegment(*medium, ray, ray.tMin, tFree);
            if (T.Tray.isBlack()) {
                scope.counters.sceneQueriesSkipped++;
                return true;
            }
            const SurfaceFreeBox* boundary = scene_.boundaryBox(medium);
            if (boundary && tFree < ray.tMax) {
                // The box's exit is the medium's boundary: cross it as the loop below would,
                // without the query that finds it.
                scope.counters.sceneQueriesSkipped++;
                medium = boundary->outside;
                ray = target.from(boundary->originPastExit(ray, tFree));
                restFrom = ray.tMin;
                onlyBlockersLeft = boundary->onlyPassThrough;
                chargeRay(RayKind::Shadow, scope.rays, scope.counters);
                return false;
            }
            restFrom = tFree;
            restSlack = 0.1f * rayOffsetScale(ray.at(tFree));
            return false;
        }
        ();
        if (ended) return {};
    }
    if (onlyBlockersLeft) {
        // No surface lets a shadow ray through (in the scene, or past the boundary box it
        // has left), so none can change its medium either: one any-hit query decides
        // visibility, and the segment lies in `medium` throughout. Tracking only runs for a
        // visible light.
        if (scene_.occluded(ray)) return {};
        if (medium && ray.tMax > restFrom + restSlack) {
            trackSegment(*medium, ray, restFrom, ray.tMax);
            if (T.Tray.isBlack()) return {};
        }
    } else {
        // March the shadow ray through boundaries: any non-null surface blocks it. Each
        // segment after a crossing is re-aimed at the same end point (scene/shadow_ray.h).
        for (int crossing = 0; crossing < kMaxShadowCrossings; ++crossing) {
            SurfaceInteraction hit;
            const bool blockedOrCrossed = scene_.intersect(ray, hit);
            if (blockedOrCrossed && !hit.shape->bsdf->isNull()) {
                // Surfaces with a pass-through lobe (thindielectric, mask) attenuate the
                // shadow ray by their null transmission (Mitsuba 3's volpath); others block it.
                const Rgb through = hit.shape->bsdf->nullTransmission(BsdfQuery{hit.uv},
                                                                      hit.shading.toLocal(hit.wo));
                if (through.isBlack()) return {};
                T.Tray *= through;
            }
            const float segmentEnd = blockedOrCrossed ? hit.t : ray.tMax;
            if (medium && segmentEnd > restFrom + restSlack) {
                trackSegment(*medium, ray, restFrom, segmentEnd);
                if (T.Tray.isBlack()) return {};
            }
            if (!blockedOrCrossed) break;
            medium = mediumAfterCrossing(hit, ray.d, medium);
            ray = target.from(hit);
            restFrom = ray.tMin;
            restSlack = 0;
            chargeRay(RayKind::Shadow, scope.rays, scope.counters);
        }
    }
    const Rgb rL = weights.rU * T.rL * lightPdf;
    const Rgb rU = weights.rU * T.rU * scatterPdf;
    const Rgb num = weights.beta * f * T.Tray * es->radiance;
    const float denom = lightOnly ? rL.average() : (rL + rU).average();
    return denom > 0 ? num / denom : Rgb();
}

Rgb VolumeLighting::surfaceEmission(const SurfaceInteraction& si, const ArrivingPath& path) const {
    const Emitter* e = si.shape->emitter.get();
    const Rgb Le = e->radianceSurface(si, si.wo);
    if (Le.isBlack()) return {};
    if (path.specular || lightSampling_ == LightSampling::ScatterOnly)
        return path.weights.beta * Le / path.weights.rU.average();
    if (lightSampling_ == LightSampling::EmitterOnly) return {};
    const Rgb rL = path.weights.rL * (scene_.emitterPmf(e) * e->pdfSurface(path.previous, si));
    return path.weights.beta * Le / (path.weights.rU + rL).average();
}

Rgb VolumeLighting::escapedRadiance(const Vec3& d, const ArrivingPath& path) const {
    Rgb L;
    for (const Emitter* e : scene_.infiniteEmitters()) {
        const Rgb Le = e->radianceEscaped(d);
        if (Le.isBlack()) continue;
        if (path.specular || lightSampling_ == LightSampling::ScatterOnly) {
            L += path.weights.beta * Le / path.weights.rU.average();
        } else if (lightSampling_ == LightSampling::Mis) {
            const Rgb rL =
                path.weights.rL * (scene_.emitterPmf(e) * e->pdfEscaped(path.previous, d));
            L += path.weights.beta * Le / (path.weights.rU + rL).average();
        }
    }
    return L;
}

}  // namespace ears
