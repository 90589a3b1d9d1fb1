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
#include "media/tracking.h"
#include "render/integrator.h"
#include "render/policy_specialisation.h"
#include "rrs/policy.h"
#include "rrs/stochastic_rounding.h"
#include "scene/scene.h"
#include "scene/shadow_ray.h"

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

struct SampleScope {
    Pcg32& rng;
    RenderCounters& counters;
    TrackingWork work;
    int hero = 0;
    double rays = 0;
    CameraSampleResult* auxiliary = nullptr;  // set while the first surface is not found
    DepthFactorSums* factors = nullptr;       // non-null when false-colour maps are recorded
};

// The medium on the far side of a boundary crossed in direction `d`. Only shapes that
// declare an interior or exterior medium change it (Mitsuba's rule); the others are
// surfaces inside the current medium.
const Medium* mediumAfterCrossing(const SurfaceInteraction& si, const Vec3& d,
                                  const Medium* current) {
    const Shape& s = *si.shape;
    if (!s.interior && !s.exterior) return current;
    return dot(d, si.ng) > 0 ? s.exterior : s.interior;
}

Rgb safeRatio(const Rgb& a, const Rgb& b) { return safeDivide(a, b); }

// `Policy`: the policy's concrete class (render/policy_specialisation.h), or RrsPolicy.
template <class Policy>
class VolPathIntegrator final : public Integrator {
public:
    VolPathIntegrator(const Scene& scene, Policy& policy, const PathSettings& settings)
        : scene_(scene), policy_(policy), settings_(settings) {
        maxDepth_ = settings.maxDepth < 0 ? settings.workDepthCap
                                          : std::min(settings.maxDepth, settings.workDepthCap);
        unlimited_ = settings.maxDepth < 0;
        learns_ = policy.learns();
    }

    const char* name() const override { return "volpath"; }

    CameraSampleResult sample(const CameraSampleInput& in, Pcg32& rng,
                              RenderCounters& counters) const override {
        CameraSampleResult result;
        SampleScope scope{rng, counters, TrackingWork{}, 0, 0.0, nullptr};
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
        result.cost = scope.rays;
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
    // Follows a ray from the last vertex to the next real event (medium scattering,
    // absorption, a surface, or escape), crossing null boundaries, and returns the pixel
    // contribution of everything found from there on.
    Rgb traceSegment(Ray ray, VolPathState& st, SampleScope& scope) const {
        Rgb L;
        const bool cameraRay = st.depth == 0;
        for (int crossing = 0; crossing < kMaxBoundaryCrossings; ++crossing) {
            SurfaceInteraction si;
            const bool hit = scene_.intersect(ray, si);
            const float tEnd = hit ? si.t : ray.tMax;
            // The surface vertex's decision data load during the medium walk (wasted, and
            // cheap, when the path scatters in the medium or crosses a null boundary).
            const int64_t surfaceSlot =
                learns_ && hit ? policy_.prepareVertex(VertexKind::Surface, si.p, ray.d) : -1;
            if (st.medium) {
                const Medium& medium = *st.medium;
                // Emission found on this segment belongs to a path of length depth + 1,
                // which the caller has checked against max_depth.
                const bool emissive = medium.isEmissive() && !(cameraRay && settings_.hideEmitters);
                bool scattered = false, absorbed = false;
                Vec3 scatterPoint;
                MediumSample scatterCoefficients;
                const Rgb Tmaj = sampleMajorantWalk(
                    medium, ray, ray.tMin, tEnd, scope.hero, scope.rng, scope.work,
                    [&](const Vec3& p, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tm) {
                        if (emissive)
                            L += emissionAtCollision(ms, sigmaMaj, Tm, scope.hero, st.weights);
                        // Real collisions always scatter, weighted by the albedo (as in
                        // Mitsuba 3's volpath); roulette and splitting act at the vertex.
                        const MediumEvent e = chooseCollisionAlbedoWeighted(
                            ms, sigmaMaj, Tm, scope.hero, scope.rng.nextFloat(), st.weights);
                        if (e == MediumEvent::Null) return true;
                        ++scope.work.realCollisions;
                        if (e == MediumEvent::Absorb) {
                            absorbed = true;
                        } else {
                            scattered = true;
                            scatterPoint = p;
                            scatterCoefficients = ms;
                        }
                        return false;
                    });
                if (scope.work.limitHit || absorbed) return L;
                if (scattered) {
                    if (st.depth + 1 < maxDepth_)
                        L += scatterInMedium(scatterPoint, -ray.d, scatterCoefficients, st, scope);
                    else if (unlimited_)
                        scope.counters.depthCapHits++;
                    return L;
                }
                if (!applyEscape(Tmaj, scope.hero, st.weights)) return L;
            }
            if (!hit) {
                if (!(cameraRay && settings_.hideEmitters)) L += escapedRadiance(ray.d, st);
                return L;
            }
            if (si.shape->emitter && !(cameraRay && settings_.hideEmitters))
                L += surfaceEmission(si, st);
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

    Rgb escapedRadiance(const Vec3& d, const VolPathState& st) const {
        Rgb L;
        for (const Emitter* e : scene_.infiniteEmitters()) {
            const Rgb Le = e->radianceEscaped(d);
            if (Le.isBlack()) continue;
            if (st.specular || lightSampling() == LightSampling::ScatterOnly) {
                L += st.weights.beta * Le / st.weights.rU.average();
            } else if (lightSampling() == LightSampling::Mis) {
                const Rgb rL =
                    st.weights.rL * (scene_.emitterPmf(e) * e->pdfEscaped(st.previous, d));
                L += st.weights.beta * Le / (st.weights.rU + rL).average();
            }
        }
        return L;
    }

    Rgb surfaceEmission(const SurfaceInteraction& si, const VolPathState& st) const {
        const Emitter* e = si.shape->emitter.get();
        const Rgb Le = e->radianceSurface(si, si.wo);
        if (Le.isBlack()) return {};
        if (st.specular || lightSampling() == LightSampling::ScatterOnly)
            return st.weights.beta * Le / st.weights.rU.average();
        if (lightSampling() == LightSampling::EmitterOnly) return {};
        const Rgb rL = st.weights.rL * (scene_.emitterPmf(e) * e->pdfSurface(st.previous, si));
        return st.weights.beta * Le / (st.weights.rU + rL).average();
    }

    // Asks the policy for the vertex's factor, with the splitting budget applied.
    float rrsFactor(const VertexContext& ctx, const SampleScope& scope) const {
        float q = policy_.factor(ctx);
        if (q > 1.0f && scope.rays > settings_.maxRaysPerSample) q = 1.0f;
        return q;
    }

    void countVertex(float q, int n, int depth, SampleScope& scope) const {
        scope.counters.scatteringVertices++;
        if (scope.factors) scope.factors->add(depth, q);
        if (depth == 1) {
            scope.counters.primarySplitSum += q;
            scope.counters.primaryVertices++;
        }
        if (n == 0) scope.counters.killedVertices++;
        if (n > 1) {
            scope.counters.splitVertices++;
            scope.counters.extraBranches += uint64_t(n - 1);
        }
    }

    // Splats the vertex's statistics in radiance units relative to the vertex.
    void record(const VertexContext& ctx, const Rgb& sum, const Rgb& sumSq, float q, double cost,
                int n) const {
        // Contributions were computed with beta / q; undo both to get Lr samples.
        const Rgb toVertex = safeRatio(Rgb(q), ctx.throughput);
        policy_.record(ctx, sum * toVertex, sumSq * toVertex * toVertex, cost, n);
    }

    Rgb scatterInMedium(const Vec3& p, const Vec3& wo, const MediumSample& ms,
                        const VolPathState& st, SampleScope& scope) const {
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
        const float q = rrsFactor(ctx, scope);
        const int n = q == 1.0f ? 1 : stochasticRound(q, scope.rng.nextFloat());
        countVertex(q, n, vertexDepth, scope);

        const double raysBefore = scope.rays;
        Rgb sum, sumSq;
        for (int i = 0; i < n; ++i) {
            VolPathState child = st;
            child.weights.beta /= q;
            child.depth = vertexDepth;
            child.previous = p;
            Rgb c;
            c += nextEvent(p, nullptr, wo, &phase, nullptr, BsdfQuery{}, Vec3(), child, scope);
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
            sum += c;
            sumSq += c * c;
        }
        const double cost = scope.rays - raysBefore;
        if (learns_) record(ctx, sum, sumSq, q, cost, n);
        return sum;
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
        ctx.direction = -si.wo;
        ctx.kind = VertexKind::Surface;
        ctx.depth = vertexDepth;
        ctx.throughput = st.weights.beta / st.weights.rU.average();
        ctx.relativeWeight = ctx.throughput * st.relativeScale;
        ctx.smooth = smooth;
        ctx.cacheSlot = cacheSlot;
        float q = 1.0f;
        if (smooth) {
            if (policy_.usesAlbedo()) ctx.albedo = bsdf.albedo(query);
            q = rrsFactor(ctx, scope);
        }
        const int n = q == 1.0f ? 1 : stochasticRound(q, scope.rng.nextFloat());
        if (smooth) countVertex(q, n, vertexDepth, scope);

        // Real (non-null) scattering here would be vertex number vertexDepth.
        const bool mayScatter = vertexDepth < maxDepth_;
        const double raysBefore = scope.rays;
        Rgb sum, sumSq;
        for (int i = 0; i < n; ++i) {
            VolPathState child = st;
            child.weights.beta /= q;
            child.depth = vertexDepth;
            child.previous = si.p;
            Rgb c;
            if (smooth && mayScatter)
                c += nextEvent(si.p, &si, si.wo, nullptr, &bsdf, query, woLocal, child, scope);
            const std::optional<BsdfSample> bs =
                bsdf.sample(query, woLocal, scope.rng.nextFloat(), scope.rng.next2D());
            if (bs && !bs->weight.isBlack() && (bs->lobe & kLobeNull)) {
                // Pass-through (thindielectric transmission, a mask's hole): as in Mitsuba 3
                // this is no scattering vertex. Depth, the last real vertex, its direction
                // pdf (rL) and the specular flag stay those of the prefix.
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
                    child.weights.rL = bs->pdf > 0 ? child.weights.rU / bs->pdf : child.weights.rU;
                    child.specular = bs->isDelta();
                    child.medium = mediumAfterCrossing(si, wi, st.medium);
                    chargeRay(RayKind::Continuation, scope.rays, scope.counters);
                    c += traceSegment(si.spawnRay(wi), child, scope);
                }
            }
            sum += c;
            sumSq += c * c;
        }
        const double cost = scope.rays - raysBefore;
        if (learns_ && smooth) record(ctx, sum, sumSq, q, cost, n);
        return sum;
    }

    // Next-event estimation from a surface (si, bsdf) or medium (phase) vertex, with
    // ratio-tracked transmittance through media and null boundaries and spectral MIS.
    Rgb nextEvent(const Vec3& p, const SurfaceInteraction* si, const Vec3& wo,
                  const PhaseFunction* phase, const Bsdf* bsdf, const BsdfQuery& query,
                  const Vec3& woLocal, const VolPathState& st, SampleScope& scope) const {
        const float uLight = scope.rng.nextFloat();
        const Vec2 uPoint = scope.rng.next2D();
        if (st.depth + 1 > maxDepth_) return {};
        float pmf = 0;
        const Emitter* emitter = scene_.sampleEmitter(uLight, &pmf);
        if (!emitter) return {};
        chargeRay(RayKind::Shadow, scope.rays, scope.counters);
        const std::optional<EmitterSample> es = emitter->sample(p, uPoint);
        if (!es || !(es->pdf > 0) || es->radiance.isBlack()) return {};
        if (!es->delta && lightSampling() == LightSampling::ScatterOnly) return {};

        Rgb f;
        float scatterPdf = 0;
        const Medium* medium = st.medium;
        const ShadowTarget target(*es);
        Ray ray = si ? target.from(*si) : target.from(p);
        if (si) {
            const Vec3 wiLocal = si->shading.toLocal(es->wi);
            if (settings_.strictNormals && dot(es->wi, si->ng) * wiLocal.z <= 0) return {};
            f = bsdf->eval(query, woLocal, wiLocal);
            scatterPdf = bsdf->pdf(query, woLocal, wiLocal);
            medium = mediumAfterCrossing(*si, es->wi, st.medium);
        } else {
            const float value = phase->eval(wo, es->wi);
            f = Rgb(value);
            scatterPdf = phase->pdf(wo, es->wi);
        }
        if (f.isBlack()) return {};

        // March the shadow ray through boundaries: any non-null surface blocks it. Each
        // segment after a crossing is re-aimed at the same end point (scene/shadow_ray.h).
        SpectralTransmittance T;
        const TransmittanceRoulette roulette{0.05f};
        for (int crossing = 0; crossing < kMaxBoundaryCrossings; ++crossing) {
            SurfaceInteraction hit;
            const bool blockedOrCrossed = scene_.intersect(ray, hit);
            if (blockedOrCrossed && !hit.shape->bsdf->isNull()) {
                // Surfaces with a pass-through lobe (thindielectric, mask) attenuate the
                // shadow ray by their null transmission (Mitsuba 3's volpath); others block.
                const Rgb through = hit.shape->bsdf->nullTransmission(BsdfQuery{hit.uv},
                                                                      hit.shading.toLocal(hit.wo));
                if (through.isBlack()) return {};
                T.Tray *= through;
            }
            const float tEnd = blockedOrCrossed ? hit.t : ray.tMax;
            if (medium) {
                const SpectralTransmittance seg = spectralMisTransmittance(
                    *medium, ray, 0.0f, tEnd, scope.hero, scope.rng, scope.work, roulette);
                T.Tray *= seg.Tray;
                T.rU *= seg.rU;
                T.rL *= seg.rL;
                if (T.Tray.isBlack()) return {};
            }
            if (!blockedOrCrossed) break;
            medium = mediumAfterCrossing(hit, ray.d, medium);
            ray = target.from(hit);
            chargeRay(RayKind::Shadow, scope.rays, scope.counters);
        }
        const float lightPdf = es->pdf * pmf;
        const Rgb rL = st.weights.rU * T.rL * lightPdf;
        const Rgb rU = st.weights.rU * T.rU * scatterPdf;
        const Rgb num = st.weights.beta * f * T.Tray * es->radiance;
        const bool lightOnly = es->delta || lightSampling() == LightSampling::EmitterOnly;
        const float denom = lightOnly ? rL.average() : (rL + rU).average();
        return denom > 0 ? num / denom : Rgb();
    }

    LightSampling lightSampling() const { return settings_.lightSampling; }

    const Scene& scene_;
    Policy& policy_;
    PathSettings settings_;
    int maxDepth_ = 0;
    bool unlimited_ = true;
    bool learns_ = false;
};

}  // namespace

std::unique_ptr<Integrator> makeVolPathIntegrator(const Scene& scene, RrsPolicy& policy,
                                                  const PathSettings& settings) {
    return makeSpecialisedIntegrator<VolPathIntegrator>(scene, policy, settings);
}

}  // namespace ears
