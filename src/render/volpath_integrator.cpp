// Volumetric path tracer: the null-scattering path integral of Miller et al. 2019 with
// spectral (hero-channel) MIS, as in pbrt-v4's volpath, written as the same recursion over
// scattering vertices as the surface integrator so that the RRS policy decides the number
// of continuations at surface AND medium vertices.
//
// Estimates here are carried in pixel units: a path holds beta (throughput over the hero
// channel's pdf) and the rescaled pdf ratios rU, rL; every emission term is
// beta * Le / average(r). Those terms do not factor into "prefix x vertex" products, so a
// vertex's reflected-radiance estimate (what a learning policy records) is recovered by
// dividing its pixel-unit contribution by the prefix throughput beta / average(rU).
#include <cmath>

#include "media/medium.h"
#include "media/medium_dispatch.h"
#include "media/tracking.h"
#include "render/integrator.h"
#include "render/policy_specialisation.h"
#include "render/rrs_vertex.h"
#include "render/surface_bin_direction.h"
#include "render/volume_lighting.h"
#include "rrs/direction_bins.h"
#include "rrs/policy.h"
#include "scene/medium_boundary.h"
#include "scene/scene.h"

namespace ears {

namespace {

constexpr int kMaxBoundaryCrossings = 256;

struct VolPathState {
    SpectralMisPath weights;         // beta, rU, rL
    const Medium* medium = nullptr;  // medium the current ray travels in
    int depth = 0;                   // index of the last real scattering vertex (0 = camera)
    bool specular = true;            // the current ray's direction came from a delta lobe
    Vec3 previous;                   // position of the last real vertex (for light pdfs)
    Rgb relativeScale{1.0f};
};

// Per-camera-sample bookkeeping shared by the whole splitting tree.
struct SampleScope : RrsSampleScope {
    SampleScope(Pcg32& r, RenderCounters& c, const CostModel& m) : RrsSampleScope(r, c) {
        RrsSampleScope::work = &work;
        model = m;
    }
    SampleScope(const SampleScope&) = delete;  // the base points at this scope's work

    TrackingWork work;
    int hero = 0;
    CameraSampleResult* auxiliary = nullptr;  // set until the first real event (surface or medium)
};

Rgb safeRatio(const Rgb& a, const Rgb& b) { return safeDivide(a, b); }

// `Policy`: the policy's concrete class (render/policy_specialisation.h), or RrsPolicy.
template <class Policy>
class VolPathIntegrator final : public Integrator {
public:
    VolPathIntegrator(const Scene& scene, Policy& policy, const PathSettings& settings)
        : scene_(scene),
          lighting_(scene, settings.strictNormals, settings.lightSampling),
          policy_(policy),
          settings_(settings) {
        maxDepth_ = settings.maxDepth < 0 ? settings.workDepthCap
                                          : std::min(settings.maxDepth, settings.workDepthCap);
        unlimited_ = settings.maxDepth < 0;
        learns_ = policy.learns();
        walksFirst_ = scene.surfaceFreeMedia() > 0;
    }

    const char* name() const override { return "volpath"; }

    CameraSampleResult sample(const CameraSampleInput& in, Pcg32& rng,
                              RenderCounters& counters) const override {
        CameraSampleResult result;
        SampleScope scope(rng, counters, settings_.costModel);
        scope.work.limit = settings_.maxMediumCollisions;
        // The hero channel drives all distance sampling of this camera sample; one-sample
        // MIS over the three choices (the division by average(r)) keeps every channel
        // unbiased and free of colour noise.
        scope.hero = std::min(2, int(rng.nextFloat() * 3.0f));
        counters.cameraSamples++;
        if (in.wantAuxiliary) scope.auxiliary = &result;
        if (in.recordFactors) scope.factors = &result.factors;
        if (maxDepth_ > 0) {
            VolPathState st;
            st.medium = scene_.cameraMedium;
            st.relativeScale = in.relativeScale;
            st.previous = in.ray.o;
            chargeRay(RayKind::Camera, scope.rays, counters);
            result.radiance = traceSegment(in.ray, st, scope);
        }
        result.cost = scope.cost();
        counters.realScatterEvents += scope.work.realCollisions;
        counters.nullCollisions += scope.work.nullCollisions();
        counters.majorantSteps += scope.work.segments;
        if (scope.work.limitHit) counters.workBoundHits++;
        if (!result.radiance.isFinite()) {
            counters.nonFiniteSamples++;
            result.radiance = Rgb();
        }
        return result;
    }

private:
    // How a walk before the scene query ended.
    enum class WalkFirst {
        Ended,    // in the box: the segment is done, L has its light
        Crossed,  // at the box's exit, which is the medium's boundary: ray and medium are
                  // those past it, and the next segment starts there
        Reached,  // at the box's exit: the query follows, and the walk goes on past it
    };

    // The walk of a ray that starts in a medium box no surface enters, to the box's exit at
    // tFree, before the scene is queried: most walks in a dense medium end in a collision
    // there, and those need no query at all. When the box's faces are the medium's
    // boundary, a walk that reaches the exit needs none either.
    // Out of line, with its own copy of traceSegment's walk: every arrangement that shared
    // the walk with traceSegment's loop ran homogeneous fog 1-9 % slower
    // (docs/performance.md, "Walks before scene queries").
    [[gnu::noinline]] WalkFirst walkBeforeQuery(Ray& ray, float tFree, VolPathState& st,
                                                SampleScope& scope, Rgb& L) const {
        const auto& medium = static_cast<const HeterogeneousMedium&>(*st.medium);
        // Emission found on this segment belongs to a path of length depth + 1,
        // which the caller has checked against max_depth.
        const bool emissive = medium.isEmissive() && !(st.depth == 0 && settings_.hideEmitters);
        bool scattered = false, absorbed = false;
        Vec3 scatterPoint;
        MediumSample scatter;  // the coefficients where the walk ended
        const auto onCollision = [&](const Vec3& p, const MediumSample& ms, const Rgb& sigmaMaj,
                                     const Rgb& Tm) {
            if (emissive) L += emissionAtCollision(ms, sigmaMaj, Tm, scope.hero, st.weights);
            const MediumEvent e = chooseCollisionAlbedoWeighted(ms, sigmaMaj, Tm, scope.hero,
                                                                scope.rng.nextFloat(), st.weights);
            if (e == MediumEvent::Null) return true;
            ++scope.work.realCollisions;
            scatter = ms;
            (e == MediumEvent::Absorb ? absorbed : scattered) = true;
            scatterPoint = p;
            return false;
        };
        const Rgb Tmaj = sampleMajorantWalk(medium, ray, ray.tMin, tFree, scope.hero, scope.rng,
                                            scope.work, onCollision);
        if (scope.work.limitHit) return WalkFirst::Ended;
        if (!scattered && !absorbed) {
            if (!applyEscape(Tmaj, scope.hero, st.weights)) return WalkFirst::Ended;
            const SurfaceFreeBox* boundary = scene_.boundaryBox(st.medium);
            if (!boundary || !(tFree < ray.tMax)) return WalkFirst::Reached;
            // The index-matched crossing traceSegment makes at a null boundary, without the
            // query that would find it.
            scope.counters.sceneQueriesSkipped++;
            st.medium = boundary->outside;
            ray.o = boundary->originPastExit(ray, tFree);
            ray.tMin = 0;
            ray.tMax = kInfinity;
            chargeRay(RayKind::Continuation, scope.rays, scope.counters);
            return WalkFirst::Crossed;
        }
        scope.counters.sceneQueriesSkipped++;
        if (scope.auxiliary) {  // as in traceSegment: the medium's features
            scope.auxiliary->albedo = safeRatio(scatter.sigmaS, scatter.sigmaT());
            scope.auxiliary->normal = Vec3(0.0f);
            scope.auxiliary = nullptr;
        }
        if (absorbed) return WalkFirst::Ended;
        if (st.depth + 1 < maxDepth_) {
            const int resolution = settings_.mediumDirectionResolution > 0
                                       ? settings_.mediumDirectionResolution
                                       : directionResolutionForPhase(medium.phase().anisotropy());
            const int64_t mediumSlot =
                learns_ ? policy_.prepareVertex(VertexKind::Medium, scatterPoint, ray.d, resolution)
                        : -1;
            L += scatterInMedium(scatterPoint, -ray.d, scatter, st, scope, resolution, mediumSlot);
        } else if (unlimited_) {
            scope.counters.depthCapHits++;
        }
        return WalkFirst::Ended;
    }

    // Follows a ray from the last vertex to the next real event (medium scattering,
    // absorption, a surface, or escape), crossing null boundaries, and returns the pixel
    // contribution of everything found from there on.
    Rgb traceSegment(Ray ray, VolPathState& st, SampleScope& scope) const {
        Rgb L;
        const bool cameraRay = st.depth == 0;
        for (int crossing = 0; crossing < kMaxBoundaryCrossings; ++crossing) {
            // Where the walk after the scene query starts: past the box's exit (and a
            // boundary that lies on its face) when the walk went there first. The rest is
            // empty but for an open boundary: past the box, either the medium's boundary was
            // crossed or sigma_t is zero. Only grid media have such boxes.
            float walkFrom = ray.tMin;
            if (walksFirst_ && st.medium && st.medium->kind() == MediumKind::Grid) {
                const float tFree = scene_.surfaceFreeEnd(st.medium, ray);
                if (tFree > ray.tMin) {
                    const WalkFirst walk = walkBeforeQuery(ray, tFree, st, scope, L);
                    if (walk == WalkFirst::Ended) return L;
                    if (walk == WalkFirst::Crossed) continue;
                    walkFrom = tFree + 0.1f * rayOffsetScale(ray.at(tFree));
                }
            }
            SurfaceInteraction si;
            const bool hit = scene_.intersect(ray, si);
            const float tEnd = hit ? si.t : ray.tMax;
            // The surface vertex's decision data load during the medium walk (wasted, and
            // cheap, when the path scatters in the medium or crosses a null boundary).
            const int64_t surfaceSlot =
                learns_ && hit
                    ? policy_.prepareVertex(VertexKind::Surface, si.p, surfaceBinDirection(si),
                                            kSurfaceDirectionResolution)
                    : -1;
            if (st.medium && (walkFrom == ray.tMin || tEnd > walkFrom)) {
                const Medium& medium = *st.medium;
                // Emission found on this segment belongs to a path of length depth + 1,
                // which the caller has checked against max_depth.
                const bool emissive = medium.isEmissive() && !(cameraRay && settings_.hideEmitters);
                bool scattered = false, absorbed = false;
                Vec3 scatterPoint;
                MediumSample scatterOrAbsorb;  // the coefficients where the walk ended
                const auto onCollision = [&](const Vec3& p, const MediumSample& ms,
                                             const Rgb& sigmaMaj, const Rgb& Tm) {
                    if (emissive)
                        L += emissionAtCollision(ms, sigmaMaj, Tm, scope.hero, st.weights);
                    // Real collisions always scatter, weighted by the albedo (as in
                    // Mitsuba 3's volpath); roulette and splitting act at the vertex.
                    const MediumEvent e = chooseCollisionAlbedoWeighted(
                        ms, sigmaMaj, Tm, scope.hero, scope.rng.nextFloat(), st.weights);
                    if (e == MediumEvent::Null) return true;
                    ++scope.work.realCollisions;
                    scatterOrAbsorb = ms;
                    if (e == MediumEvent::Absorb) {
                        absorbed = true;
                    } else {
                        scattered = true;
                        scatterPoint = p;
                    }
                    return false;
                };
                const Rgb Tmaj = visitMedium(medium, [&](const auto& concrete) {
                    return sampleMajorantWalk(concrete, ray, walkFrom, tEnd, scope.hero, scope.rng,
                                              scope.work, onCollision);
                });
                if (scope.work.limitHit) return L;
                if ((scattered || absorbed) && scope.auxiliary) {
                    // The camera path's first real event is in the medium: its features are
                    // the medium's (single-scattering albedo, no normal). Left unset, the
                    // first surface found later in the path would stand in for them, and the
                    // denoiser would demodulate the medium's light by that surface's albedo.
                    scope.auxiliary->albedo =
                        safeRatio(scatterOrAbsorb.sigmaS, scatterOrAbsorb.sigmaT());
                    scope.auxiliary->normal = Vec3(0.0f);
                    scope.auxiliary = nullptr;
                }
                if (absorbed) return L;
                if (scattered) {
                    if (st.depth + 1 < maxDepth_) {
                        const int resolution =
                            settings_.mediumDirectionResolution > 0
                                ? settings_.mediumDirectionResolution
                                : directionResolutionForPhase(medium.phase().anisotropy());
                        const int64_t mediumSlot =
                            learns_ ? policy_.prepareVertex(VertexKind::Medium, scatterPoint, ray.d,
                                                            resolution)
                                    : -1;
                        L += scatterInMedium(scatterPoint, -ray.d, scatterOrAbsorb, st, scope,
                                             resolution, mediumSlot);
                    } else if (unlimited_)
                        scope.counters.depthCapHits++;
                    return L;
                }
                if (!applyEscape(Tmaj, scope.hero, st.weights)) return L;
            }
            if (!hit) {
                if (!(cameraRay && settings_.hideEmitters))
                    L += lighting_.escapedRadiance(ray.d, arriving(st));
                return L;
            }
            if (si.shape->emitter && !(cameraRay && settings_.hideEmitters))
                L += lighting_.surfaceEmission(si, arriving(st));
            const Bsdf& bsdf = *si.shape->bsdf;
            if (bsdf.isNull()) {
                // Index-matched boundary: change media, keep direction, depth and weights.
                st.medium = mediumAfterCrossing(si, ray.d, st.medium);
                ray.o = si.spawnOrigin(ray.d);
                ray.tMin = 0;
                ray.tMax = kInfinity;
                chargeRay(RayKind::Continuation, scope.rays, scope.counters);
                continue;
            }
            if (scope.auxiliary) {
                scope.auxiliary->albedo = bsdf.albedo(BsdfQuery{si.uv});
                scope.auxiliary->normal = si.shading.n;
                scope.auxiliary = nullptr;
            }
            // A BSDF with a pass-through (null) lobe, like thindielectric, may still let the
            // path continue at the depth limit: crossing it is not a bounce (Mitsuba 3).
            const bool passable = (bsdf.lobes() & kLobeNull) != 0;
            if (st.depth + 1 < maxDepth_ || passable)
                L += scatterAtSurface(si, st, scope, surfaceSlot);
            else if (unlimited_)
                scope.counters.depthCapHits++;
            return L;
        }
        return L;
    }

    static ArrivingPath arriving(const VolPathState& st) {
        return ArrivingPath{st.weights, st.specular, st.previous};
    }
    static TrackingScope tracking(SampleScope& scope) {
        return TrackingScope{scope.rng, scope.work, scope.hero, scope.rays, scope.counters};
    }

    ShadowRoulette shadowRoulette(VertexKind kind, const VolPathState& st) const {
        return ShadowRoulette{policy_.shadowRouletteEdge(kind), st.relativeScale};
    }

    // Contributions carry pixel units with the prefix divided by q: q / throughput turns
    // them back into the vertex's reflected-radiance estimate.
    static Rgb toVertexUnits(float q, const VertexContext& ctx) {
        return safeRatio(Rgb(q), ctx.throughput);
    }

    // `directionResolution`, `cacheSlot`: the vertex's direction bins and what
    // RrsPolicy::prepareVertex returned for it (-1: not asked). Inlined into both callers
    // (traceSegment and walkBeforeQuery), as it was into traceSegment alone.
    EARS_ALWAYS_INLINE Rgb scatterInMedium(const Vec3& p, const Vec3& wo, const MediumSample& ms,
                                           const VolPathState& st, SampleScope& scope,
                                           int directionResolution, int64_t cacheSlot) const {
        const int vertexDepth = st.depth + 1;
        const PhaseFunction& phase = st.medium->phase();
        VertexContext ctx;
        ctx.position = p;
        ctx.direction = -wo;
        ctx.kind = VertexKind::Medium;
        ctx.depth = vertexDepth;
        // The collision weight already holds the albedo; like a surface vertex, the
        // context's throughput is the prefix before it, so that throughput x albedo (classic
        // RR) and the recorded vertex radiance (which then includes the albedo) keep their
        // surface meaning.
        ctx.albedo = safeRatio(ms.sigmaS, ms.sigmaT());
        ctx.throughput = safeRatio(st.weights.beta, ctx.albedo) / st.weights.rU.average();
        ctx.relativeWeight = ctx.throughput * st.relativeScale;
        ctx.smooth = true;
        ctx.directionResolution = directionResolution;
        ctx.cacheSlot = cacheSlot;
        const RrsVertexOutcome v = rrsVertex(
            policy_, ctx, true, learns_, settings_.maxRaysPerSample, scope,
            [&](float q) {
                VolPathState child = st;
                child.weights.beta /= q;
                child.depth = vertexDepth;
                child.previous = p;
                LightingVertex lv;
                lv.p = p;
                lv.wo = wo;
                lv.phase = &phase;
                lv.medium = st.medium;
                Rgb c = lighting_.nextEvent(lv, child.weights, tracking(scope),
                                            shadowRoulette(VertexKind::Medium, st));
                const PhaseSample ps = phase.sample(wo, scope.rng.next2D());
                if (ps.pdf > 0 && ps.weight > 0) {
                    child.weights.beta *= ps.weight;
                    child.weights.rL = child.weights.rU / ps.pdf;
                    child.specular = false;
                    Ray ray;
                    ray.o = p;
                    ray.d = ps.wi;
                    chargeRay(RayKind::Continuation, scope.rays, scope.counters);
                    c += traceSegment(ray, child, scope);
                }
                return c;
            },
            [&](float q) { return toVertexUnits(q, ctx); });
        return v.sum;
    }

    // `cacheSlot`: what RrsPolicy::prepareVertex returned for the vertex (-1: not asked).
    Rgb scatterAtSurface(const SurfaceInteraction& si, const VolPathState& st, SampleScope& scope,
                         int64_t cacheSlot) const {
        const int vertexDepth = st.depth + 1;
        const Bsdf& bsdf = *si.shape->bsdf;
        const BsdfQuery query{si.uv};
        const Vec3 woLocal = si.shading.toLocal(si.wo);
        const bool smooth = bsdf.hasSmoothComponent();
        VertexContext ctx;
        ctx.position = si.p;
        // Only the statistics cache reads it (a virtual call the other methods skip).
        ctx.direction = learns_ ? surfaceBinDirection(si) : -si.wo;
        ctx.kind = VertexKind::Surface;
        ctx.depth = vertexDepth;
        ctx.throughput = st.weights.beta / st.weights.rU.average();
        ctx.relativeWeight = ctx.throughput * st.relativeScale;
        ctx.smooth = smooth;
        ctx.cacheSlot = cacheSlot;
        if (smooth && policy_.usesAlbedo()) ctx.albedo = bsdf.albedo(query);

        // Real (non-null) scattering here would be vertex number vertexDepth.
        const bool mayScatter = vertexDepth < maxDepth_;
        const RrsVertexOutcome v = rrsVertex(
            policy_, ctx, smooth, learns_, settings_.maxRaysPerSample, scope,
            [&](float q) {
                VolPathState child = st;
                child.weights.beta /= q;
                child.depth = vertexDepth;
                child.previous = si.p;
                Rgb c;
                if (smooth && mayScatter) {
                    LightingVertex lv;
                    lv.p = si.p;
                    lv.wo = si.wo;
                    lv.si = &si;
                    lv.bsdf = &bsdf;
                    lv.query = query;
                    lv.woLocal = woLocal;
                    lv.medium = st.medium;
                    c += lighting_.nextEvent(lv, child.weights, tracking(scope),
                                             shadowRoulette(VertexKind::Surface, st));
                }
                const std::optional<BsdfSample> bs =
                    bsdf.sample(query, woLocal, scope.rng.nextFloat(), scope.rng.next2D());
                if (bs && !bs->weight.isBlack() && (bs->lobe & kLobeNull)) {
                    // Pass-through (thindielectric transmission, a mask's hole): as in
                    // Mitsuba 3 this is no scattering vertex. Depth, the last real vertex, its
                    // direction pdf (rL) and the specular flag stay those of the prefix.
                    const Vec3 wi = si.shading.toWorld(bs->wi);
                    VolPathState through = st;
                    through.weights.beta *= bs->weight / q;
                    through.medium = mediumAfterCrossing(si, wi, st.medium);
                    chargeRay(RayKind::Continuation, scope.rays, scope.counters);
                    c += traceSegment(si.spawnRay(wi), through, scope);
                } else if (bs && !bs->weight.isBlack() && !mayScatter) {
                    if (unlimited_) scope.counters.depthCapHits++;
                } else if (bs && !bs->weight.isBlack()) {
                    const Vec3 wi = si.shading.toWorld(bs->wi);
                    if (!settings_.strictNormals || dot(wi, si.ng) * bs->wi.z > 0) {
                        child.weights.beta *= bs->weight;
                        child.weights.rL =
                            bs->pdf > 0 ? child.weights.rU / bs->pdf : child.weights.rU;
                        child.specular = bs->isDelta();
                        child.medium = mediumAfterCrossing(si, wi, st.medium);
                        chargeRay(RayKind::Continuation, scope.rays, scope.counters);
                        c += traceSegment(si.spawnRay(wi), child, scope);
                    }
                }
                return c;
            },
            [&](float q) { return toVertexUnits(q, ctx); });
        return v.sum;
    }

    const Scene& scene_;
    VolumeLighting lighting_;
    Policy& policy_;
    PathSettings settings_;
    int maxDepth_ = 0;
    bool unlimited_ = true;
    bool learns_ = false;
    bool walksFirst_ = false;  // some medium has a box that no surface enters
};

}  // namespace

std::unique_ptr<Integrator> makeVolPathIntegrator(const Scene& scene, RrsPolicy& policy,
                                                  const PathSettings& settings) {
    return makeSpecialisedIntegrator<VolPathIntegrator>(scene, policy, settings);
}

}  // namespace ears
