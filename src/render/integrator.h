// The per-camera-sample estimator interface. The render loop owns pixels, threads and
// budgets; an integrator turns one camera ray into a radiance estimate (a splitting tree
// when the RRS policy splits) and reports the tree's cost.
#pragma once

#include <memory>

#include "core/rgb.h"
#include "core/rng.h"
#include "core/vec.h"
#include "render/cost_model.h"
#include "render/light_sampling.h"
#include "render/render_stats.h"
#include "rrs/vertex_context.h"

namespace ears {

class Scene;
class RrsPolicy;

struct CameraSampleInput {
    Ray ray;
    // Per-channel relativeErrorScale(pixel estimate) (rrs/image_statistics.h, by default
    // 1 / sqrt(I^2 + 0.01)): turns absolute throughput into the relative
    // prefix weight T that EARS and ADRRS use. Unused by other policies.
    Rgb relativeScale{1.0f};
    bool wantAuxiliary = false;  // fill albedo/normal at the first real event (docs/denoiser.md)
    bool recordFactors = false;  // sum the RRS factors of depth-1..3 vertices (false-colour maps)
};

// Per camera sample sums of the RRS factors q met at depths 1, 2 and 3, per vertex kind
// (surface and medium vertices get maps of their own).
struct DepthFactorSums {
    static constexpr int kDepths = 3;
    static constexpr int kKinds = 2;  // indexed by VertexKind
    // [kind][depth - 1]
    float sum[kKinds][kDepths] = {};
    float count[kKinds][kDepths] = {};
    void add(VertexKind kind, int depth, float q) {
        if (depth >= 1 && depth <= kDepths) {
            sum[size_t(kind)][depth - 1] += q;
            count[size_t(kind)][depth - 1] += 1;
        }
    }
};

struct CameraSampleResult {
    Rgb radiance;
    double cost = 0;  // rays traced for this camera sample (the whole tree)
    Rgb albedo;       // auxiliary features (when requested)
    Vec3 normal;
    DepthFactorSums factors;  // when requested
};

struct IntegratorSettings;

class Integrator {
public:
    virtual ~Integrator() = default;
    virtual CameraSampleResult sample(const CameraSampleInput& in, Pcg32& rng,
                                      RenderCounters& counters) const = 0;
    virtual const char* name() const = 0;
};

struct PathSettings {
    int maxDepth = -1;  // Mitsuba semantics; -1 unlimited
    bool hideEmitters = false;
    bool strictNormals = false;                        // see IntegratorSettings::strictNormals
    LightSampling lightSampling = LightSampling::Mis;  // --light-sampling (self-checks)
    // Bins per axis of the medium vertices' direction histogram; 0 = by phase function
    // (rrs/direction_bins.h). --medium-bins, for A/B runs.
    int mediumDirectionResolution = 0;
    CostModel costModel;            // what a path's work costs (--cost); rays only by default
    int workDepthCap = 1000;        // hard bound on path depth when maxDepth is unlimited
    double maxRaysPerSample = 1e5;  // splitting budget per camera sample (no more splits beyond)
    uint64_t maxMediumCollisions = 1000000;  // work bound per camera sample in media
};

// Surface-only unidirectional path tracer with NEE and MIS.
std::unique_ptr<Integrator> makePathIntegrator(const Scene& scene, RrsPolicy& policy,
                                               const PathSettings& settings);

// Volumetric path tracer (null-scattering path integral with spectral MIS, NEE through
// media and null boundaries). Only chosen for scenes that contain media.
std::unique_ptr<Integrator> makeVolPathIntegrator(const Scene& scene, RrsPolicy& policy,
                                                  const PathSettings& settings);

}  // namespace ears
