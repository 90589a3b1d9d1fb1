// A volumetric toy problem with a known optimum (issue 9): a slab of purely scattering,
// isotropic medium seen from above through a narrow field of view, lit from below by a
// directional light, with single scattering only (max_depth 2). Everything a medium vertex
// learns has a closed form:
//   * a camera sample first scatters at depth s below the top with density sigma e^(-sigma s)
//     (s < D), at height z = D - s, with throughput 1 (albedo 1);
//   * each continuation there is one light sample, whose shadow ray carries the closed-form
//     transmittance r = e^(-sigma z) (homogeneous medium, delta light) until the shadow
//     roulette: below r = 0.05 it survives with probability r / 0.05 and carries 0.05. Its
//     reflected radiance is Lr = p E r / s with probability s = min(1, r / 0.05), else 0,
//     p = 1 / (4 pi): E[Lr] = p E r, E[Lr^2] = (p E r)^2 / s;
//   * its cost: the shadow ray (1), its crossing of the bottom face when it survives (s),
//     the phase-sampled continuation ray (1) and its crossing of the box when it leaves
//     without a collision (the escape probability over isotropic directions);
//   * the pixel value I = p E sigma D e^(-sigma D) everywhere.
// With roulette only (EARS-RR) and one factor per cache leaf (a z slice), the toy model of
// rrs/fixed_point.h is then exact, and its fixed point is the optimum EARS converges to.
// The test renders with the real learning loop and compares the factors it learned at
// medium vertices with the fixed point, within four standard errors of the learned
// statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/integrator.h"
#include "render/learning_render.h"
#include "render_test_util.h"
#include "rrs/ears_policy.h"
#include "rrs/fixed_point.h"
#include "rrs/image_statistics.h"
#include "scene/scene.h"

namespace ears {
namespace {

constexpr double kSigma = 1.0;  // sigma_t = sigma_s
// Thick enough (6 mean free paths) that the vertices high in the slab, far from the light,
// are worth rouletting: the optimum is below 1 in the upper slices.
constexpr double kDepth = 6.0;  // slab thickness D
constexpr double kIrradiance = 1.0;
constexpr double kPhase = 1.0 / (4.0 * M_PI);
constexpr int kSlices = 8;  // the medium root's pre-split leaves along z

// The slab's x and y extent is wide, and offset so that the camera's footprint around
// (0, 0) lies inside one column of the pre-split grid (leaf edges at -30 + 12.5 k).
const char* kScene = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="1"/>
    <transform name="to_world"><lookat origin="0, 0, 12" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <medium type="homogeneous" id="slab">
    <rgb name="sigma_t" value="1"/><rgb name="albedo" value="1"/><phase type="isotropic"/>
  </medium>
  <shape type="cube">
    <transform name="to_world"><scale x="50" y="50" z="3"/><translate x="20" y="20" z="3"/></transform>
    <bsdf type="null"/><ref name="interior" id="slab"/>
  </shape>
  <emitter type="directional">
    <vector name="direction" x="0" y="0" z="1"/>
    <rgb name="irradiance" value="1"/>
  </emitter>
</scene>)";

// Probability that an isotropic direction from height z leaves the slab without a
// collision: 1/2 int_0^1 (e^(-sigma (D - z) / mu) + e^(-sigma z / mu)) dmu.
double escapeProbability(double z) {
    const int n = 2000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double mu = (i + 0.5) / n;
        sum += std::exp(-kSigma * (kDepth - z) / mu) + std::exp(-kSigma * z / mu);
    }
    return 0.5 * sum / n;
}

constexpr double kShadowRoulette = 0.05;  // VolumeLighting's shadow-ray roulette threshold

struct Slice {
    double probability = 0;  // of a camera sample scattering first in the slice
    // Conditional on that: E[Lr], E[Lr^2], E[Lr^4] (for the error of the learned E[Lr^2])
    // and the cost.
    double meanLr = 0, secondLr = 0, fourthLr = 0, cost = 0;
};

// Quadrature over the slice's depths with the free-flight density.
Slice slice(int k) {
    const double zLo = kDepth * k / kSlices, zHi = kDepth * (k + 1) / kSlices;
    const int n = 400;
    Slice s;
    double weight = 0;
    for (int i = 0; i < n; ++i) {
        const double z = zLo + (zHi - zLo) * (i + 0.5) / n;
        const double depthBelowTop = kDepth - z;
        const double density = kSigma * std::exp(-kSigma * depthBelowTop);
        const double reach = std::exp(-kSigma * z);
        const double survival = std::min(1.0, reach / kShadowRoulette);
        const double survivor = kPhase * kIrradiance * reach / survival;  // Lr when it survives
        weight += density;
        s.meanLr += density * survival * survivor;
        s.secondLr += density * survival * std::pow(survivor, 2);
        s.fourthLr += density * survival * std::pow(survivor, 4);
        s.cost += density * (2.0 + survival + escapeProbability(z));
    }
    s.probability = weight * (zHi - zLo) / n;
    s.meanLr /= weight;
    s.secondLr /= weight;
    s.fourthLr /= weight;
    s.cost /= weight;
    return s;
}

TEST(VolumetricToy, LearnedMediumFactorsConvergeToTheFixedPoint) {
    auto scene = test::sceneFromXml(kScene);
    ASSERT_TRUE(scene->hasMedia());

    // The known optimum: the toy model's fixed point with roulette only.
    const double pixel = kPhase * kIrradiance * kSigma * kDepth * std::exp(-kSigma * kDepth);
    // EARS' relative prefix weight T, the pixel's relative-error scale.
    const double relative = relativeErrorScale(Rgb(float(pixel))).r;
    ToyProblem toy;
    // Every camera sample traces its camera ray and crosses the top face; those that pass
    // through without scattering also cross the bottom face.
    toy.prefixCost = 2.0 + std::exp(-kSigma * kDepth);
    std::vector<Slice> slices;
    for (int k = 0; k < kSlices; ++k) {
        slices.push_back(slice(k));
        ToyStratum st;
        st.probability = slices.back().probability;
        st.prefixWeight = relative;
        st.suffixMean = slices.back().meanLr;
        st.suffixVariance = slices.back().secondLr - st.suffixMean * st.suffixMean;
        st.suffixCost = slices.back().cost;
        toy.strata.push_back(st);
    }
    EXPECT_NEAR(toyIntegral(toy) / relative, pixel, 1e-4 * pixel);
    const ToyIterationResult optimum = iterateToyFixedPoint(toy, std::vector<double>(kSlices, 1.0),
                                                            RrsMode::RussianRoulette, 10000, 1e-13);
    ASSERT_TRUE(optimum.converged);

    // The real learning loop, on a cache whose leaves are the pre-split slices (no further
    // splits) and usable from a few thousand samples.
    RrsParams params;
    params.sceneBounds = scene->bounds();
    params.mediaBounds = scene->mediaBounds();
    params.usableThreshold = 800;
    params.splitThreshold = uint64_t(1) << 40;
    params.outlierRejection = 0;
    params.earsStartDepth = 1;  // the toy's only decision is at the first vertex
    EarsPolicy policy(params, /*allowSplitting=*/false);
    PathSettings settings;
    settings.maxDepth = 2;
    auto integrator = makeVolPathIntegrator(*scene, policy, settings);
    LearningBudget budget;
    budget.spp = 6000;
    PassOptions pass;
    pass.seed = 17;
    const LearningResult result =
        renderLearning(*scene, *integrator, policy, budget, pass, 0.0, nullptr, {});
    ASSERT_FALSE(result.iterations.empty());
    // The image is unbiased: its mean over the 64 pixels against I, within four standard
    // errors (the toy's variance at the optimum, over every camera sample).
    double merged = 0;
    for (const Rgb& px : result.merged.pixels()) merged += px.r;
    merged /= double(result.merged.pixels().size());
    const double cameraSamples = double(result.merged.pixels().size()) * budget.spp;
    const double imageError =
        std::sqrt(toyVariance(toy, optimum.factors, RrsMode::RussianRoulette) /
                  (relative * relative) / cameraSamples);
    EXPECT_NEAR(merged, pixel, 4.0 * imageError);

    // The image factor in use at the end, and its statistical error from V's.
    const IterationRecord& last = result.iterations.back();
    const double imageFactor = last.nextFactor;
    const double optimumGlobal =
        std::sqrt(toyCost(toy, optimum.factors) /
                  toyVariance(toy, optimum.factors, RrsMode::RussianRoulette));
    for (int k = 0; k < kSlices; ++k) {
        SCOPED_TRACE("slice " + std::to_string(k));
        VertexContext ctx;
        ctx.kind = VertexKind::Medium;
        ctx.depth = 1;
        ctx.position = Vec3(0.0f, 0.0f, float(kDepth * (k + 0.5) / kSlices));
        ctx.direction = Vec3(0, 0, -1);
        ctx.directionResolution = 1;
        ctx.throughput = Rgb(1.0f);
        ctx.relativeWeight = relativeErrorScale(Rgb(float(merged)));
        const float learned = policy.factor(ctx);
        const BinEstimate e =
            policy.cache().lookup(VertexKind::Medium, ctx.position, ctx.direction, 1);
        ASSERT_TRUE(e.valid);
        ASSERT_GT(e.count, 800);
        ASSERT_EQ(e.depth, 3);  // the slice's own leaf, not an ancestor
        // Relative standard error of the learned E[Lr^2] (from the slice's E[Lr^4]), of V
        // (from the last iteration) and of the pixel estimate in T; q goes with the square
        // root of the first two and linearly with T.
        const Slice& sl = slices[size_t(k)];
        const double m2Error =
            std::sqrt((sl.fourthLr / (sl.secondLr * sl.secondLr) - 1.0) / e.count);
        const double vError = last.varianceRelativeError;
        const double sigma = std::sqrt(0.25 * m2Error * m2Error + 0.25 * vError * vError +
                                       std::pow(imageError / pixel, 2));
        const double expected = std::min(1.0, std::max(0.05, optimum.factors[size_t(k)]));
        EXPECT_NEAR(learned, expected, expected * (4.0 * sigma + 0.01))
            << "image factor " << imageFactor << " (optimum " << optimumGlobal << ")";
        // The learned second moment over cost itself (what the factor is made of).
        const double factorR = slices[size_t(k)].secondLr / slices[size_t(k)].cost;
        EXPECT_NEAR(e.factorR[0], factorR, factorR * (4.0 * m2Error + 0.01));
    }
    EXPECT_NEAR(imageFactor, optimumGlobal,
                optimumGlobal * (4.0 * last.varianceRelativeError + 0.02));
}

}  // namespace
}  // namespace ears
