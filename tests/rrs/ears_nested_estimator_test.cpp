// The whole learning chain on a synthetic nested estimator (a 1D "path tracer"): classic
// pre-training, cache splats, image statistics, EARS decisions.
// - With one scattering vertex the problem is exactly the paper's 2D toy problem, so the
//   learned factors must follow the toy fixed-point iteration step by step.
// - With eight vertices the estimator must stay unbiased whatever the learned factors
//   (z-test), EARS must use both roulette and splitting, and efficiency must improve.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "rrs/ears_policy.h"
#include "rrs/fixed_point.h"
#include "rrs/image_statistics.h"
#include "rrs/stochastic_rounding.h"
#include "support/statistics.h"

namespace ears {
namespace {

constexpr float kAlbedo = 0.6f;
// On a cell boundary of the cache's 8^3 grid, so that no cell mixes the two regions.
constexpr float kBrightEdge = 0.25f;

// Vertex positions x in [0, 1) along a line; x < 0.25 is a bright but noisy region (the
// "light sample" finds 20 with probability 0.05: mean 1, variance 19), the rest a dim,
// noise-free region (0.1). Every continuation moves to a uniform x with weight kAlbedo.
double lightSample(float x, Pcg32& rng) {
    return x < kBrightEdge ? (rng.nextFloat() < 0.05f ? 20.0 : 0.0) : 0.1;
}

double truth(int maxDepth) {
    const double meanNee = kBrightEdge * 1.0 + (1 - kBrightEdge) * 0.1;
    double sum = 0, a = 1;
    for (int d = 0; d < maxDepth; ++d, a *= kAlbedo) sum += meanNee * a;
    return sum;
}

struct Counters {
    long split = 0, rouletted = 0, vertices = 0;
};

struct Estimate {
    double value;
    double cost;
};

VertexContext vertexAt(float x, int depth, float throughput, double pixelEstimate) {
    VertexContext ctx;
    ctx.position = Vec3(x, 0.5f, 0.5f);
    ctx.direction = Vec3(0, 0, 1);
    ctx.depth = depth;
    ctx.throughput = Rgb(throughput);
    ctx.relativeWeight = Rgb(throughput / float(pixelEstimate + 0.01));
    ctx.albedo = Rgb(kAlbedo);
    return ctx;
}

// Reflected radiance at a vertex; `throughput` is the prefix weight (already divided by
// earlier factors). The pixel estimate is the truth (a perfect surrogate). Each atomic
// continuation costs two rays (light sample + continuation), the camera ray one.
Estimate reflected(RrsPolicy& policy, float x, int depth, int maxDepth, float throughput,
                   Pcg32& rng, Counters& counters) {
    const VertexContext ctx = vertexAt(x, depth, throughput, truth(maxDepth));
    const float q = policy.factor(ctx);
    const int n = stochasticRound(q, rng.nextFloat());
    counters.vertices++;
    if (q > 1) counters.split++;
    if (q < 1) counters.rouletted++;
    double sum = 0, sumSq = 0, cost = 0;
    for (int i = 0; i < n; ++i) {
        double c = lightSample(x, rng);
        cost += 2;
        if (depth < maxDepth) {
            const Estimate sub = reflected(policy, rng.nextFloat(), depth + 1, maxDepth,
                                           throughput * kAlbedo / q, rng, counters);
            c += kAlbedo * sub.value;
            cost += sub.cost;
        }
        sum += c;
        sumSq += c * c;
    }
    if (policy.learns()) policy.record(ctx, Rgb(float(sum)), Rgb(float(sumSq)), cost, n);
    return {q > 0 ? sum / q : 0.0, cost};
}

RrsParams nestedParams() {
    RrsParams params;
    params.sceneBounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    params.usableThreshold = 2000;
    params.splitThreshold = 1000000;  // keep the 8^3 grid
    params.rrDepth = 3;
    params.earsStartDepth = 1;  // the paper's toy problem decides at the first vertex
    return params;
}

struct IterationResult {
    IterationEstimate estimate;
    std::vector<double> values;
    Counters counters;
};

// One iteration of `samples` camera samples in 1-spp passes of 10,000 "pixels". No
// outlier rejection: a bright hit is 1 % of the samples here, not 0.001 % as in an image.
IterationResult runIteration(EarsPolicy& policy, ImageStatistics& stats, int iteration, int samples,
                             int maxDepth, Pcg32& rng) {
    IterationResult r;
    policy.beginIteration(iteration);
    stats.beginIteration();
    const Rgb estimate{static_cast<float>(truth(maxDepth))};
    ImageStatistics::Accumulator acc = stats.makeAccumulator();
    for (int s = 0; s < samples; ++s) {
        const Estimate e = reflected(policy, rng.nextFloat(), 1, maxDepth, 1.0f, rng, r.counters);
        acc.add(Rgb(float(e.value)), estimate, 1 + e.cost);
        r.values.push_back(e.value);
        if ((s + 1) % 10000 == 0 || s + 1 == samples) {
            stats.merge(acc);
            stats.endPass();
        }
    }
    r.estimate = stats.endIteration();
    policy.endIteration(r.estimate.imageFactor);
    return r;
}

TEST(EarsNestedEstimator, SingleVertexFollowsTheToyFixedPoint) {
    const int maxDepth = 1;
    const RrsParams params = nestedParams();
    EarsPolicy policy(params, true);
    ImageStatistics stats(0);
    Pcg32 rng(56, 78);

    // The same problem as toy strata, in relative units (weight 1 / (I + 0.01)).
    ToyProblem toy;
    const double w = 1.0 / (truth(maxDepth) + 0.01);
    toy.strata = {ToyStratum{kBrightEdge, w, 1.0, 19.0, 2.0},
                  ToyStratum{1 - kBrightEdge, w, 0.1, 0.0, 2.0}};
    toy.prefixCost = 1;
    std::vector<double> expected = {1.0, 1.0};  // classic RR from depth 3: nothing at depth 1

    for (int it = 0; it < params.pretrainIterations + 6; ++it) {
        runIteration(policy, stats, it, 40000, maxDepth, rng);
        policy.beginIteration(it + 1);
        // After the pass with factors s_k, the next factors are gamma(s_k).
        expected = toyFixedPointStep(toy, expected, RrsMode::Joint);
        if (it + 1 < params.pretrainIterations) expected = {1.0, 1.0};
        if (it + 1 < params.pretrainIterations) continue;
        const float bright = policy.factor(vertexAt(0.1f, 1, 1.0f, truth(maxDepth)));
        const float dim = policy.factor(vertexAt(0.6f, 1, 1.0f, truth(maxDepth)));
        // Noise: V from 40k samples with 1 % bright hits has a relative standard error of
        // about sqrt(1 / (0.01 * 40000)) = 5 %, the factor (~V^-1/2) half of it, the local
        // variance similar; 5 sigma of the combined ~4 % is 20 %.
        EXPECT_NEAR(bright, expected[0], 0.2 * expected[0]) << "after iteration " << it;
        EXPECT_NEAR(dim, expected[1], 0.2 * expected[1]) << "after iteration " << it;
    }
    // The toy optimum splits the bright region and roulettes the dim one.
    EXPECT_GT(expected[0], 4.0);
    EXPECT_LT(expected[1], 0.25);
}

TEST(EarsNestedEstimator, LearnsRrsStaysUnbiasedAndGainsEfficiency) {
    const int maxDepth = 8;
    const RrsParams params = nestedParams();
    EarsPolicy policy(params, true);
    ImageStatistics stats(0);
    Pcg32 rng(12, 34);
    const int iterations = params.pretrainIterations + 4;
    IterationResult r;
    double classicEfficiency = 0;
    for (int it = 0; it < iterations; ++it) {
        r = runIteration(policy, stats, it, 40000, maxDepth, rng);
        if (it == 0) classicEfficiency = 1 / (r.estimate.variance * r.estimate.cost);
        // Every iteration's image is unbiased, pre-training or not (Sidak over iterations).
        const test::MeanEstimate m = test::meanAndError(r.values);
        const double z = (m.mean - truth(maxDepth)) / m.standardError;
        EXPECT_GT(test::twoSidedNormalP(z), test::sidakLevel(1e-4, iterations))
            << "iteration " << it << ": mean " << m.mean << " vs " << truth(maxDepth)
            << ", z = " << z;
    }
    // The last iteration used learned factors, with both roulette and splitting.
    EXPECT_FALSE(policy.pretraining());
    EXPECT_GT(r.counters.split, r.counters.vertices / 100);
    EXPECT_GT(r.counters.rouletted, r.counters.vertices / 100);
    // Measured about 2.1x after four learning iterations; V has a ~5 % standard error per
    // iteration, so 1.5x is far from both 1x and the measured gain.
    const double efficiency = 1 / (r.estimate.variance * r.estimate.cost);
    EXPECT_GT(efficiency, 1.5 * classicEfficiency)
        << "classic " << classicEfficiency << ", EARS " << efficiency;
}

}  // namespace
}  // namespace ears
