// Unidirectional surface path tracer written as a recursion over scattering vertices, so
// that a vertex can be continued several times (splitting) or not at all (roulette), and
// so that each vertex learns its own reflected-radiance estimate and subtree cost.
#include <cmath>

#include "render/integrator.h"
#include "render/policy_specialisation.h"
#include "render/rrs_vertex.h"
#include "render/surface_bin_direction.h"
#include "render/surface_lighting.h"
#include "rrs/policy.h"
#include "scene/scene.h"

namespace ears {

namespace {

// What the recursion carries from the camera to a vertex.
struct PathPrefix {
    Rgb throughput{1.0f};  // divided by the RRS factors along the way
    Rgb relativeScale{1.0f};
    int depth = 1;
};

struct VertexResult {
    Rgb reflected;  // the vertex's estimate of reflected radiance (already divided by q)
    double cost = 0;
};

// Per-camera-sample bookkeeping shared by the whole splitting tree; its cost is the rays
// traced so far.
using SampleScope = RrsSampleScope;

// `Policy`: the policy's concrete class (render/policy_specialisation.h), or RrsPolicy.
template <class Policy>
class PathIntegrator final : public Integrator {
public:
    PathIntegrator(const Scene& scene, Policy& policy, const PathSettings& settings)
        : scene_(scene),
          lighting_(scene, settings.strictNormals, settings.lightSampling),
          policy_(policy),
          settings_(settings) {
        maxDepth_ = settings.maxDepth < 0 ? settings.workDepthCap
                                          : std::min(settings.maxDepth, settings.workDepthCap);
        unlimited_ = settings.maxDepth < 0;
        learns_ = policy.learns();
    }

    const char* name() const override { return "path"; }

    CameraSampleResult sample(const CameraSampleInput& in, Pcg32& rng,
                              RenderCounters& counters) const override {
        CameraSampleResult result;
        SampleScope scope(rng, counters);
        if (in.recordFactors) scope.factors = &result.factors;
        counters.cameraSamples++;
        if (maxDepth_ == 0) return result;
        SurfaceInteraction si;
        chargeRay(RayKind::Camera, scope.rays, counters);
        const bool hit = lighting_.traceThroughNull(in.ray, si, scope.rays, counters);
        if (!hit) {
            if (!settings_.hideEmitters) result.radiance = lighting_.escapedRadiance(in.ray.d);
            result.cost = scope.cost();
            return result;
        }
        // The first vertex's decision data load while the emission and auxiliaries are read.
        const int64_t slot =
            learns_ && maxDepth_ > 1
                ? policy_.prepareVertex(VertexKind::Surface, si.p, surfaceBinDirection(si),
                                        kSurfaceDirectionResolution)
                : -1;
        if (si.shape->emitter && !settings_.hideEmitters)
            result.radiance += si.shape->emitter->radianceSurface(si, si.wo);
        if (in.wantAuxiliary) {
            result.normal = si.shading.n;
            result.albedo = si.shape->bsdf->albedo(BsdfQuery{si.uv});
        }
        if (maxDepth_ > 1) {
            PathPrefix prefix;
            prefix.relativeScale = in.relativeScale;
            const VertexResult v = scatter(si, prefix, scope, slot);
            result.radiance += v.reflected;
        }
        result.cost = scope.cost();
        if (!result.radiance.isFinite()) {
            counters.nonFiniteSamples++;
            result.radiance = Rgb();
        }
        return result;
    }

private:
    // Estimates radiance reflected at `si` towards si.wo: NEE plus one BSDF sample per
    // continuation, recursing into the next vertex.
    // `cacheSlot` is what RrsPolicy::prepareVertex returned for the vertex (-1: not asked).
    VertexResult scatter(const SurfaceInteraction& si, const PathPrefix& prefix, SampleScope& scope,
                         int64_t cacheSlot = -1) const {
        const Bsdf& bsdf = *si.shape->bsdf;
        const BsdfQuery query{si.uv};
        const Vec3 woLocal = si.shading.toLocal(si.wo);
        const bool smooth = bsdf.hasSmoothComponent();

        VertexContext ctx;
        ctx.position = si.p;
        // Only the statistics cache reads it (a virtual call the other methods skip).
        ctx.direction = learns_ ? surfaceBinDirection(si) : -si.wo;
        ctx.kind = VertexKind::Surface;
        ctx.depth = prefix.depth;
        ctx.throughput = prefix.throughput;
        ctx.relativeWeight = prefix.throughput * prefix.relativeScale;
        ctx.smooth = smooth;
        ctx.cacheSlot = cacheSlot;

        if (smooth && policy_.usesAlbedo()) ctx.albedo = bsdf.albedo(query);
        const double costBefore = scope.cost();
        const RrsVertexOutcome v = rrsVertex(
            policy_, ctx, smooth, learns_, settings_.maxRaysPerSample, scope,
            [&](float q) {
                return continuation(si, bsdf, query, woLocal, smooth, prefix, q, scope);
            },
            [](float) { return Rgb(1.0f); });
        VertexResult r;
        r.reflected = v.q > 0 ? v.sum / v.q : Rgb();
        r.cost = scope.cost() - costBefore;
        return r;
    }

    // One atomic continuation: a light sample and a BSDF sample (power-heuristic MIS), and
    // the recursion into the vertex the BSDF sample found.
    Rgb continuation(const SurfaceInteraction& si, const Bsdf& bsdf, const BsdfQuery& query,
                     const Vec3& woLocal, bool smooth, const PathPrefix& prefix, float q,
                     SampleScope& scope) const {
        Rgb contribution;
        // A path through this vertex and one more segment has depth + 1 segments.
        const bool mayReachLight = prefix.depth + 1 <= maxDepth_;
        if (smooth && mayReachLight)
            contribution +=
                lighting_.nextEvent(si, bsdf, query, woLocal, scope.rng, scope.rays, scope.counters,
                                    ShadowRoulette{policy_.shadowRouletteEdge(VertexKind::Surface),
                                                   prefix.throughput * prefix.relativeScale / q});

        const float uLobe = scope.rng.nextFloat();
        const Vec2 uDir = scope.rng.next2D();
        const std::optional<BsdfSample> bs = bsdf.sample(query, woLocal, uLobe, uDir);
        if (!bs || bs->weight.isBlack() || !mayReachLight) return contribution;
        const Vec3 wi = si.shading.toWorld(bs->wi);
        // strictNormals: reject samples whose geometric side disagrees with the shading side.
        if (settings_.strictNormals && dot(wi, si.ng) * bs->wi.z <= 0 && !(bs->lobe & kLobeNull))
            return contribution;

        SurfaceInteraction next;
        chargeRay(RayKind::Continuation, scope.rays, scope.counters);
        const Ray ray = si.spawnRay(wi);
        const bool scattersAgain = prefix.depth + 1 < maxDepth_;
        const bool hit = lighting_.traceThroughNull(ray, next, scope.rays, scope.counters);
        const bool useMis = !bs->isDelta();
        if (!hit) {
            contribution += bs->weight * lighting_.escapedRadianceMis(si.p, wi, bs->pdf, useMis);
            return contribution;
        }
        // The next vertex's decision data load while its emission is evaluated.
        const int64_t nextSlot =
            learns_ && scattersAgain
                ? policy_.prepareVertex(VertexKind::Surface, next.p, surfaceBinDirection(next),
                                        kSurfaceDirectionResolution)
                : -1;
        if (next.shape->emitter)
            contribution += bs->weight * lighting_.hitRadianceMis(si.p, next, bs->pdf, useMis);

        if (scattersAgain) {
            PathPrefix nextPrefix;
            nextPrefix.throughput = prefix.throughput * bs->weight / q;
            nextPrefix.relativeScale = prefix.relativeScale;
            nextPrefix.depth = prefix.depth + 1;
            const VertexResult sub = scatter(next, nextPrefix, scope, nextSlot);
            contribution += bs->weight * sub.reflected;
        } else if (unlimited_) {
            scope.counters.depthCapHits++;
        }
        return contribution;
    }

    const Scene& scene_;
    SurfaceLighting lighting_;
    Policy& policy_;
    PathSettings settings_;
    int maxDepth_ = 0;
    bool unlimited_ = true;
    bool learns_ = false;
};

}  // namespace

std::unique_ptr<Integrator> makePathIntegrator(const Scene& scene, RrsPolicy& policy,
                                               const PathSettings& settings) {
    return makeSpecialisedIntegrator<PathIntegrator>(scene, policy, settings);
}

}  // namespace ears
