// The EARS and ADRRS factors and policies, their numerical stability, and the factory.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "rrs/adrrs_policy.h"
#include "rrs/ears_policy.h"
#include "rrs/fixed_point.h"
#include "rrs/policy_factory.h"

namespace ears {
namespace {

const RrsClamp kClamp{0.05f, 20.0f};

TEST(EarsFactor, FollowsTheFixedPointFormula) {
    // qS = sqrt(mean(T^2 factorS)) * imageFactor = sqrt(4) * 1.5 = 3 > 1: split.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(100.0f), Rgb(4.0f), 1.5, true, kClamp), 3.0f);
    // Colour: only the red channel has weight: mean_c = (2^2 * 3) / 3 = 4 -> qS = 2.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(2, 0, 0), Rgb(9.0f), Rgb(3, 100, 100), 1.0, true, kClamp), 2.0f);
    // qS < 1, qR = sqrt(0.25) = 0.5: roulette.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(0.25f), Rgb(0.01f), 1.0, true, kClamp), 0.5f);
    // qS < 1 < qR: neither.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(4.0f), Rgb(0.5f), 1.0, true, kClamp), 1.0f);
    // RR only: the splitting branch does not exist.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(100.0f), Rgb(4.0f), 1.5, false, kClamp), 1.0f);
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(0.25f), Rgb(4.0f), 1.0, false, kClamp), 0.5f);
    // Clamping.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(1e6f), Rgb(1e6f), 1.0, true, kClamp), 20.0f);
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(1e-9f), Rgb(0.0f), 1.0, true, kClamp), 0.05f);
}

TEST(EarsFactor, FiniteAndClampedForExtremeInputs) {
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> weights = {0,     1e-38f,  1e-20f, 1e-6f, 1, 1e6f,
                                        1e20f, FLT_MAX, inf,    NAN,   -1};
    const std::vector<float> locals = {0, 1e-38f, 1e-12f, 1, 1e12f, FLT_MAX, inf};
    const std::vector<double> globals = {0, 1e-12, 1, 1e12, 1e300, INFINITY, NAN};
    for (SplitRounding rounding : {SplitRounding::Ignored, SplitRounding::Modelled})
        for (bool split : {true, false})
            for (float t : weights)
                for (float fr : locals)
                    for (float fs : locals)
                        for (double g : globals) {
                            const float q = earsFactor(Rgb(t, 1, 0), Rgb(fr), Rgb(fs), g, split,
                                                       kClamp, rounding);
                            ASSERT_TRUE(std::isfinite(q))
                                << t << " " << fr << " " << fs << " " << g;
                            ASSERT_GE(q, kClamp.minFactor);
                            ASSERT_LE(q, split ? kClamp.maxFactor : 1.0f);
                        }
}

TEST(EarsFactor, FloatEvaluationAgreesWithTheDoubleReference) {
    // Log-uniform weights, local factors and image factors over many decades (image factors
    // down to 1e-25, where imageFactor^2 / 3 is no normal float, and a few negative ones), a
    // quarter of the channels zero and one factor in 20 negative; the float path (about
    // half of these) and the double fallback (weights beyond 1e15 or below 1e-15, huge sums,
    // tiny scales) must give the double reference's factor up to rounding. The bound: the float
    // path rounds each of T^2, T^2 f, two sums, the scale and the product once (6 roundings of 6e-8
    // in q^2, half of that in q after the square root) plus the final rounding; 1e-6 leaves a
    // margin of about 4.
    Pcg32 rng(17, 5);
    const auto logUniform = [&](float lo, float hi) {
        if (rng.nextFloat() < 0.25f) return 0.0f;
        return std::pow(10.0f, lo + (hi - lo) * rng.nextFloat());
    };
    for (int i = 0; i < 200000; ++i) {
        const Rgb t(logUniform(-20, 20), logUniform(-20, 20), logUniform(-20, 20));
        Rgb fr(logUniform(-30, 30), logUniform(-30, 30), logUniform(-30, 30));
        if (rng.nextFloat() < 0.05f) fr[int(rng.nextUint() % 3)] *= -1.0f;
        const Rgb fs = fr * rng.nextFloat();
        const float kind = rng.nextFloat();
        const double g = kind < 0.1f    ? std::pow(10.0, -25.0 + 45.0 * rng.nextFloat())
                         : kind < 0.12f ? -1.0
                                        : std::pow(10.0, -3.0 + 6.0 * rng.nextFloat());
        // The default clamp, and the smallest lower end --splitting-min allows.
        for (const RrsClamp& clamp : {kClamp, RrsClamp{1e-6f, 20.0f}})
            for (bool split : {true, false}) {
                const float fast = earsFactor(t, fr, fs, g, split, clamp);
                const float reference = earsFactorInDouble(t, fr, fs, g, split, clamp);
                ASSERT_NEAR(fast, reference, 1e-6f * reference)
                    << i << " T " << t.r << " " << t.g << " " << t.b << " fr " << fr.r << " g " << g
                    << " min " << clamp.minFactor;
            }
    }
}

// G(q) of roundingAwareSplit(): the local objective with the rounding variance.
double roundingObjective(double q, double qS2, double qR2) {
    const double f = q - std::floor(q), K = std::max(qR2 - qS2, 0.0);
    return qS2 / q + K * f * (1 - f) / (q * q) + q;
}

TEST(EarsFactor, RoundingAwareSplitting) {
    const auto modelled = [](const Rgb& fr, const Rgb& fs, const RrsClamp& clamp) {
        return earsFactor(Rgb(1.0f), fr, fs, 1.0, true, clamp, SplitRounding::Modelled);
    };
    // qS = 1.5 with K = qR^2 - qS^2 = 9: G(1.5) = 4, G(1) = 3.25, G(2) = 3.125.
    EXPECT_FLOAT_EQ(earsFactor(Rgb(1.0f), Rgb(11.25f), Rgb(2.25f), 1.0, true, kClamp), 1.5f);
    EXPECT_FLOAT_EQ(modelled(Rgb(11.25f), Rgb(2.25f), kClamp), 2.0f);
    // Capped at 1.5, the candidates are 1 and 1.5: 1 wins.
    EXPECT_FLOAT_EQ(modelled(Rgb(11.25f), Rgb(2.25f), RrsClamp{0.05f, 1.5f}), 1.0f);
    // No mean (K = 0): nothing to round away, the paper's factor.
    EXPECT_FLOAT_EQ(modelled(Rgb(2.25f), Rgb(2.25f), kClamp), 1.5f);
    // Roulette is unchanged (its model already has the rounding term).
    EXPECT_FLOAT_EQ(modelled(Rgb(0.25f), Rgb(0.01f), kClamp), 0.5f);
    EXPECT_FLOAT_EQ(
        earsFactor(Rgb(1.0f), Rgb(11.25f), Rgb(2.25f), 1.0, false, kClamp, SplitRounding::Modelled),
        1.0f);

    // Over random (qS, K), log-uniform: the choice is within 1 % of G's minimum over a
    // grid of step 0.001 on [1, 20] and never worse than qS itself.
    Pcg32 rng(31, 7);
    for (int i = 0; i < 2000; ++i) {
        const double qS = std::exp(std::log(20.0) * rng.nextDouble());
        const double qS2 = qS * qS, qR2 = qS2 * (1 + std::exp(-4 + 8 * rng.nextDouble()));
        const double q = roundingAwareSplit(qS2, qR2, 0.05, 20.0);
        ASSERT_GE(q, 1.0);
        ASSERT_LE(q, 20.0);
        double best = INFINITY;
        for (int j = 0; j <= 19000; ++j)
            best = std::min(best, roundingObjective(1.0 + 0.001 * j, qS2, qR2));
        const double g = roundingObjective(q, qS2, qR2);
        ASSERT_LE(g, 1.01 * best) << "qS " << qS << " qR^2 " << qR2;
        ASSERT_LE(g, roundingObjective(std::min(qS, 20.0), qS2, qR2)) << "qS " << qS;
    }
}

TEST(EarsFactor, RoundingAwareFloatEvaluationAgreesWithTheDoubleReference) {
    // As FloatEvaluationAgreesWithTheDoubleReference, for splitting factors: where the two
    // candidates' objectives are almost tied the float and double paths may pick different
    // ones, so agreement is in the objective G (rrs/fixed_point.h), evaluated in double.
    Pcg32 rng(19, 3);
    const auto logUniform = [&](float lo, float hi) {
        return std::pow(10.0f, lo + (hi - lo) * rng.nextFloat());
    };
    int splits = 0;
    for (int i = 0; i < 100000; ++i) {
        const Rgb t(logUniform(-3, 3), logUniform(-3, 3), logUniform(-3, 3));
        const Rgb fs(logUniform(-6, 6), logUniform(-6, 6), logUniform(-6, 6));
        const Rgb fr = fs * Rgb(logUniform(0, 2), logUniform(0, 2), logUniform(0, 2));
        const double g = std::pow(10.0, -3.0 + 6.0 * rng.nextFloat());
        const float fast = earsFactor(t, fr, fs, g, true, kClamp, SplitRounding::Modelled);
        const float reference =
            earsFactorInDouble(t, fr, fs, g, true, kClamp, SplitRounding::Modelled);
        double qS2 = 0, qR2 = 0;
        for (int c = 0; c < 3; ++c) {
            qS2 += double(t[c]) * t[c] * fs[c] * g * g / 3;
            qR2 += double(t[c]) * t[c] * fr[c] * g * g / 3;
        }
        if (!(qS2 > 1.0) || reference >= kClamp.maxFactor) {
            ASSERT_NEAR(fast, reference, 1e-6f * reference) << i;
            continue;
        }
        ++splits;
        ASSERT_NEAR(roundingObjective(fast, qS2, qR2), roundingObjective(reference, qS2, qR2),
                    1e-5 * roundingObjective(reference, qS2, qR2))
            << i << " fast " << fast << " reference " << reference;
    }
    EXPECT_GT(splits, 10000);
}

TEST(AdrrsFactor, WeightWindow) {
    const WeightWindow w;
    EXPECT_FLOAT_EQ(adrrsFactor(0.1, w, true, kClamp), 0.3f);  // 3 r
    EXPECT_FLOAT_EQ(adrrsFactor(1.0, w, true, kClamp), 1.0f);
    EXPECT_FLOAT_EQ(adrrsFactor(5.0, w, true, kClamp), 3.0f);   // 0.6 r
    EXPECT_FLOAT_EQ(adrrsFactor(5.0, w, false, kClamp), 1.0f);  // ADRR: no splitting
    EXPECT_FLOAT_EQ(adrrsFactor(0.0, w, true, kClamp), 0.05f);
    EXPECT_FLOAT_EQ(adrrsFactor(1e300, w, true, kClamp), 20.0f);
    EXPECT_FLOAT_EQ(adrrsFactor(INFINITY, w, true, kClamp), 20.0f);
    EXPECT_FLOAT_EQ(adrrsFactor(NAN, w, true, kClamp), 1.0f);
}

RrsParams testParams() {
    RrsParams p;
    p.sceneBounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    p.usableThreshold = 10;
    p.splitThreshold = 1000000;
    p.minDecisionSamples = 0;  // the tests' bins hold tens of samples
    return p;
}

VertexContext vertex(const Vec3& p, int depth, const Rgb& relativeWeight) {
    VertexContext ctx;
    ctx.position = p;
    ctx.direction = Vec3(0, 0, -1);
    ctx.depth = depth;
    ctx.throughput = Rgb(0.5f);
    ctx.relativeWeight = relativeWeight;
    ctx.albedo = Rgb(0.8f);
    return ctx;
}

// The integrator hands the policy the slot prepareVertex() found right after the hit;
// decisions and splats through that slot must be those of a lookup from the context, and
// a copied context (describing another vertex) must not inherit the slot.
TEST(EarsPolicy, PreparedSlotGivesTheSameDecisionsAndSplats) {
    const RrsParams params = testParams();
    EarsPolicy prepared(params, true), looked(params, true);
    const Vec3 p(0.3f), d = normalize(Vec3(0.2f, -0.5f, 0.8f));
    for (int iteration = 0; iteration <= params.pretrainIterations; ++iteration) {
        prepared.beginIteration(iteration);
        looked.beginIteration(iteration);
        for (int i = 0; i < 60; ++i) {
            VertexContext a = vertex(p, 6, Rgb(1.0f));
            a.direction = d;
            a.cacheSlot = prepared.prepareVertex(VertexKind::Surface, p, d, 4);
            EXPECT_GE(int64_t(a.cacheSlot), 0);
            VertexContext b = vertex(p, 6, Rgb(1.0f));
            b.direction = d;
            EXPECT_EQ(int64_t(b.cacheSlot), -1);
            EXPECT_EQ(prepared.factor(a), looked.factor(b));
            const float lr = i % 2 ? 10.0f : 0.0f;
            prepared.record(a, Rgb(lr), Rgb(lr * lr), 2.0, 1);
            looked.record(b, Rgb(lr), Rgb(lr * lr), 2.0, 1);
        }
        prepared.endIteration(0.5);
        looked.endIteration(0.5);
    }
    EXPECT_EQ(prepared.cache().totals(VertexKind::Surface, p, d, 1).count,
              60.0 * (params.pretrainIterations + 1));
    EXPECT_EQ(prepared.cache().totals(VertexKind::Surface, p, d, 1).sumSq[0],
              looked.cache().totals(VertexKind::Surface, p, d, 1).sumSq[0]);
    // The learned factor splits here (E = 5, Var = 25, cost 2, imageFactor 0.5).
    VertexContext a = vertex(p, 6, Rgb(1.0f));
    a.direction = d;
    a.cacheSlot = prepared.prepareVertex(VertexKind::Surface, p, d, 4);
    EXPECT_GT(prepared.factor(a), 1.0f);
    VertexContext copy = a;
    EXPECT_EQ(int64_t(copy.cacheSlot), -1);
    copy.kind = VertexKind::Medium;  // nothing recorded in the medium tree: classic RR
    EXPECT_EQ(prepared.factor(copy),
              ClassicRrPolicy(params.rrDepth, params.classicMaxSurvival).factor(copy));
    // Policies without a cache have no slot to prepare.
    EXPECT_EQ(ClassicRrPolicy().prepareVertex(VertexKind::Surface, p, d, 4), -1);
}

// EARS decides from the compact bfloat16 table: its factor must be the one the full
// float estimate gives, up to the table's rounding (relative 2^-8 in the bin factors,
// so at most 2^-9 in q).
TEST(EarsPolicy, CompactDecisionTableMatchesTheFullEstimate) {
    for (const SplitRounding rounding : {SplitRounding::Ignored, SplitRounding::Modelled}) {
        RrsParams params = testParams();
        params.splitRounding = rounding;  // --split-rounding reaches the policy's factor
        EarsPolicy policy(params, true);
        Pcg32 rng(21, 4);
        std::vector<Vec3> points;
        for (int i = 0; i < 40; ++i)
            points.push_back(Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()));
        for (int iteration = 0; iteration <= params.pretrainIterations; ++iteration) {
            policy.beginIteration(iteration);
            for (const Vec3& p : points)
                for (int i = 0; i < 30; ++i) {
                    // Values that bfloat16 cannot hold exactly.
                    const float lr = 0.37f * rng.nextFloat() + (i % 3 == 0 ? 1.113f : 0.0f);
                    policy.record(vertex(p, 6, Rgb(1.0f)), Rgb(lr, 0.7f * lr, 0.3f * lr),
                                  Rgb(lr * lr, 0.49f * lr * lr, 0.09f * lr * lr), 1.7, 1);
                }
            policy.endIteration(2.3);
        }
        int compared = 0, differsFromThePaper = 0;
        for (const Vec3& p : points)
            for (float w : {0.05f, 0.3f, 1.0f, 4.0f}) {
                const VertexContext ctx = vertex(p, 6, Rgb(w, 1.3f * w, 0.6f * w));
                const BinEstimate e = policy.cache().lookup(VertexKind::Surface, p, ctx.direction);
                ASSERT_TRUE(e.valid);
                const float full = earsFactor(ctx.relativeWeight, e.factorR, e.factorS,
                                              policy.imageFactor(), true, kClamp, rounding);
                EXPECT_NEAR(policy.factor(ctx), full, std::ldexp(full, -9) + 1e-7f) << w;
                ++compared;
                differsFromThePaper +=
                    full != earsFactor(ctx.relativeWeight, e.factorR, e.factorS,
                                       policy.imageFactor(), true, kClamp, SplitRounding::Ignored);
            }
        EXPECT_EQ(compared, 160);
        EXPECT_EQ(differsFromThePaper > 0, rounding == SplitRounding::Modelled);
    }
    // Only EARS pays for the table.
    EXPECT_GT(StatisticsCache::nodeBytes(false, true), StatisticsCache::nodeBytes(false, false));
}

// --image-factor-scale: the decisions use s times the image factor the iteration measured,
// so every vertex's factor is the one the fixed point gives with that product.
TEST(EarsPolicy, ImageFactorScaleMultipliesTheMeasuredFactor) {
    RrsParams params = testParams();
    params.imageFactorScale = 2.5;
    EarsPolicy scaled(params, true);
    EarsPolicy plain(testParams(), true);
    Pcg32 rng(5, 9);
    const Vec3 p(0.3f, 0.6f, 0.2f);
    for (int iteration = 0; iteration <= params.pretrainIterations; ++iteration) {
        for (EarsPolicy* policy : {&scaled, &plain}) {
            policy->beginIteration(iteration);
            Pcg32 values = rng;  // the same samples for both
            for (int i = 0; i < 400; ++i) {
                const float lr = 0.2f + values.nextFloat();
                policy->record(vertex(p, 6, Rgb(1.0f)), Rgb(lr), Rgb(lr * lr), 1.5, 1);
            }
            policy->endIteration(1.9);
        }
        rng.nextFloat();
    }
    EXPECT_DOUBLE_EQ(plain.imageFactor(), 1.9);
    EXPECT_DOUBLE_EQ(scaled.imageFactor(), 2.5 * 1.9);
    int differ = 0;
    for (float w : {0.02f, 0.1f, 0.5f, 2.0f}) {
        const VertexContext ctx = vertex(p, 6, Rgb(w));
        const BinEstimate e = plain.cache().lookup(VertexKind::Surface, p, ctx.direction);
        ASSERT_TRUE(e.valid);
        const float expected =
            earsFactor(ctx.relativeWeight, e.factorR, e.factorS, 2.5 * 1.9, true, kClamp);
        EXPECT_NEAR(scaled.factor(ctx), expected, std::ldexp(expected, -9) + 1e-7f) << w;
        differ += scaled.factor(ctx) != plain.factor(ctx);
    }
    EXPECT_GT(differ, 0);
}

// Statistics too thin to trust: a bin with fewer than minDecisionSamples samples gives
// classic RR's factor, as an empty one does, and the learned factor once it has enough
// (issue 12, heavy tails). The bin is the one of PretrainsWithClassicThenUsesTheCache below:
// Lr in {0, 10}, cost 2, so the learned factor splits (sqrt(12.5) * 0.5).
TEST(EarsPolicy, ThinBinsFallBackToClassicRr) {
    // 150 and 300 samples over the three pre-training iterations: one each side of 256.
    for (const uint64_t samplesPerIteration : {50u, 100u}) {
        RrsParams params = testParams();
        params.minDecisionSamples = 256;
        EarsPolicy policy(params, true);
        const VertexContext ctx = vertex(Vec3(0.3f), 6, Rgb(1.0f));
        const VertexContext dim = vertex(Vec3(0.3f), 6, Rgb(0.01f));
        // Below classic RR's start depth classic RR keeps every path, and so does a thin bin.
        const VertexContext shallow = vertex(Vec3(0.3f), params.rrDepth - 1, Rgb(0.01f));
        for (int iteration = 0; iteration < params.pretrainIterations; ++iteration) {
            policy.beginIteration(iteration);
            for (uint64_t i = 0; i < samplesPerIteration / 2; ++i) {
                policy.record(ctx, Rgb(10.0f), Rgb(100.0f), 2.0, 1);
                policy.record(ctx, Rgb(0.0f), Rgb(0.0f), 2.0, 1);
            }
            policy.endIteration(0.5);
        }
        policy.beginIteration(params.pretrainIterations);
        const uint64_t samples = samplesPerIteration * uint64_t(params.pretrainIterations);
        ASSERT_EQ(policy.cache().totals(VertexKind::Surface, ctx.position, ctx.direction, 1).count,
                  double(samples));
        ASSERT_TRUE(samples == 150 || samples == 300) << samples;
        if (samples < params.minDecisionSamples) {
            // A surface vertex past pre-training has no albedo: classic's survival is the
            // throughput 0.5, whatever the weight.
            EXPECT_FLOAT_EQ(policy.factor(ctx), 0.5f) << samples;
            EXPECT_FLOAT_EQ(policy.factor(dim), 0.5f) << samples;
            EXPECT_EQ(policy.factor(shallow), 1.0f) << samples;
        } else {
            EXPECT_NEAR(policy.factor(ctx), std::sqrt(12.5) * 0.5, 1e-5) << samples;
            EXPECT_FLOAT_EQ(policy.factor(dim), 0.05f) << samples;
        }
    }
}

TEST(EarsPolicy, PretrainsWithClassicThenUsesTheCache) {
    const RrsParams params = testParams();
    EarsPolicy policy(params, true);
    ClassicRrPolicy classic(params.rrDepth, params.classicMaxSurvival);
    EXPECT_TRUE(policy.learns());
    EXPECT_TRUE(policy.needsPixelEstimate());
    VertexContext ctx = vertex(Vec3(0.3f), 6, Rgb(1.0f));

    // A noisy bin: Lr in {0, 10} with equal probability, cost 2 per continuation:
    // E = 5, M2 = 50, Var = 25 -> factorS = 12.5, factorR = 25.
    for (int iteration = 0; iteration < params.pretrainIterations; ++iteration) {
        policy.beginIteration(iteration);
        EXPECT_TRUE(policy.pretraining());
        EXPECT_TRUE(policy.usesAlbedo());  // classic RR reads it
        EXPECT_EQ(policy.factor(ctx), classic.factor(ctx));
        for (int i = 0; i < 50; ++i) {
            policy.record(ctx, Rgb(10.0f), Rgb(100.0f), 2.0, 1);
            policy.record(ctx, Rgb(0.0f), Rgb(0.0f), 2.0, 1);
        }
        policy.endIteration(0.5);
    }
    policy.beginIteration(params.pretrainIterations);
    EXPECT_FALSE(policy.pretraining());
    EXPECT_FALSE(policy.usesAlbedo());  // so the integrators skip the BSDF's albedo
    // qS = sqrt(12.5) * 0.5 = 1.768.
    EXPECT_NEAR(policy.factor(ctx), std::sqrt(12.5) * 0.5, 1e-5);
    // Tiny relative weight: roulette with qR = sqrt(25 * 1e-4) * 0.5 = 0.025 -> clamp 0.05.
    EXPECT_FLOAT_EQ(policy.factor(vertex(Vec3(0.3f), 6, Rgb(0.01f))), 0.05f);
    // Delta vertices are left alone; empty bins keep classic RR, on the throughput alone
    // at surfaces (whose albedo is no longer evaluated), times the albedo in media.
    VertexContext delta = ctx;
    delta.smooth = false;
    EXPECT_EQ(policy.factor(delta), 1.0f);
    const VertexContext empty = vertex(Vec3(0.9f), 6, Rgb(1.0f));
    EXPECT_FLOAT_EQ(policy.factor(empty), 0.5f);  // throughput 0.5
    // Medium statistics are separate: nothing recorded for media yet.
    VertexContext medium = ctx;
    medium.kind = VertexKind::Medium;
    EXPECT_FLOAT_EQ(policy.factor(medium), classic.factor(medium));
    EXPECT_FLOAT_EQ(classic.factor(medium), 0.4f);  // x albedo 0.8

    EarsPolicy rr(params, false);
    rr.beginIteration(params.pretrainIterations);
    EXPECT_EQ(rr.name(), "ears-rr");
    EXPECT_LE(rr.factor(ctx), 1.0f);
}

TEST(LearningPolicies, OnlyEarsRrsKeepsWithinVertexSums) {
    // The default: EARS-RRS' splitting factor uses the within-vertex variance; the other
    // learning methods never read it, so their caches do not pay for its sums.
    RrsParams params = testParams();
    EXPECT_TRUE(params.withinVertexVariance);
    EXPECT_TRUE(EarsPolicy(params, true).cache().params().withinVertexVariance);
    EXPECT_FALSE(EarsPolicy(params, false).cache().params().withinVertexVariance);
    EXPECT_FALSE(AdrrsPolicy(params, true).cache().params().withinVertexVariance);
    EXPECT_FALSE(AdrrsPolicy(params, false).cache().params().withinVertexVariance);
    params.withinVertexVariance = false;  // --split-variance bin
    EXPECT_FALSE(EarsPolicy(params, true).cache().params().withinVertexVariance);
}

// Zero, tiny and huge radiance, zero cost, empty bins and extreme prefix weights (a zero
// or huge pixel estimate makes T = throughput / (I + 0.01) huge or tiny) for every
// learning policy.
void expectFiniteClampedFactors(RrsPolicy& policy, const RrsParams& params) {
    // 1e18 is the largest decade whose square is still a finite float (1e30 would be dropped).
    const std::vector<float> values = {0.0f, 1e-30f, 1.0f, 1e18f, 1e30f};
    const std::vector<double> costs = {0.0, 1e-30, 1.0, 1e30};
    // Each (value, cost) pair in its own cell of the 8^3 grid.
    int cell = 0;
    std::vector<Vec3> points;
    for (float v : values)
        for (double c : costs) {
            const Vec3 p((float(cell % 8) + 0.5f) / 8, (float(cell / 8) + 0.5f) / 8, 0.5f / 8);
            points.push_back(p);
            for (int i = 0; i < 20; ++i)
                policy.record(vertex(p, 2, Rgb(1.0f)), Rgb(v), Rgb(v * v), c, 1);
            ++cell;
        }
    policy.endIteration(1.0);
    points.push_back(Vec3(0.99f));  // an empty bin
    for (double imageFactor : {0.0, 1e-20, 1.0, 1e20, double(INFINITY), double(NAN)}) {
        policy.endIteration(imageFactor);
        policy.beginIteration(1);
        for (const Vec3& p : points)
            for (float t : {0.0f, 1e-30f, 1.0f, 1e30f, FLT_MAX, float(INFINITY)}) {
                const float q = policy.factor(vertex(p, 2, Rgb(t)));
                ASSERT_TRUE(std::isfinite(q)) << policy.name();
                ASSERT_GE(q, params.splittingMin) << policy.name();
                ASSERT_LE(q, params.splittingMax) << policy.name();
            }
    }
}

TEST(LearningPolicies, ExtremeStatisticsGiveFiniteClampedFactors) {
    RrsParams params = testParams();
    params.pretrainIterations = 0;
    EarsPolicy ears(params, true);
    expectFiniteClampedFactors(ears, params);
    EarsPolicy ear(params, false);
    expectFiniteClampedFactors(ear, params);
    AdrrsPolicy adrrs(params, true);
    expectFiniteClampedFactors(adrrs, params);
}

TEST(AdrrsPolicy, UsesTheMeanFromDepthTwo) {
    RrsParams params = testParams();
    params.pretrainIterations = 1;
    AdrrsPolicy policy(params, true);
    const VertexContext ctx = vertex(Vec3(0.3f), 2, Rgb(1.0f));
    for (int i = 0; i < 20; ++i) policy.record(ctx, Rgb(4.0f), Rgb(16.0f), 3.0, 1);
    policy.endIteration(1.0);
    policy.beginIteration(1);
    // r = mean(T E) = 4 > 5/3 -> 0.6 r = 2.4.
    EXPECT_NEAR(policy.factor(ctx), 2.4f, 1e-5);
    EXPECT_NEAR(policy.factor(vertex(Vec3(0.3f), 2, Rgb(0.05f))), 0.6f, 1e-5);  // 3 r
    EXPECT_EQ(policy.factor(vertex(Vec3(0.3f), 1, Rgb(1.0f))), 1.0f);
    AdrrsPolicy adrr(params, false);
    EXPECT_EQ(adrr.name(), "adrr");
}

TEST(PolicyFactory, AcceptsAllNamesCaseInsensitively) {
    const RrsParams params = testParams();
    setLogSink([](const std::string&, const std::string&) {});
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"none", "none"},         {"noRR", "none"},          {"classic", "classic"},
        {"classicRR", "classic"}, {"classicRRA", "classic"}, {"ADRR", "adrr"},
        {"adrr", "adrr"},         {"ADRRS", "adrrs"},        {"Ears-RR", "ears-rr"},
        {"EAR", "ears-rr"},       {"ears-rrs", "ears-rrs"},  {"EARS", "ears-rrs"},
        {"eArS", "ears-rrs"}};
    for (const auto& [name, canonical] : cases) {
        const auto policy = createRrsPolicy(name, params);
        ASSERT_NE(policy, nullptr);
        EXPECT_EQ(policy->name(), canonical) << name;
        const bool learning = canonical != "none" && canonical != "classic";
        EXPECT_EQ(policy->learns(), learning) << name;
        EXPECT_EQ(policy->needsPixelEstimate(), learning) << name;
    }
    setLogSink(nullptr);
}

TEST(PolicyFactory, UnknownNameListsTheValidOnes) {
    try {
        createRrsPolicy("ears-rrss", testParams());
        FAIL() << "no exception";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("ears-rrss"), std::string::npos);
        for (const std::string& n : rrsPolicyNames())
            EXPECT_NE(msg.find(n), std::string::npos) << n;
        EXPECT_NE(msg.find("EARS"), std::string::npos);
    }
}

TEST(PolicyFactory, ClassicUsesTheStartDepth) {
    RrsParams params = testParams();
    params.rrDepth = 3;
    const auto policy = createRrsPolicy("classic", params);
    VertexContext ctx = vertex(Vec3(0.5f), 2, Rgb(1.0f));
    EXPECT_EQ(policy->factor(ctx), 1.0f);
    ctx.depth = 3;
    EXPECT_FLOAT_EQ(policy->factor(ctx), 0.4f);  // throughput 0.5 x albedo 0.8
}

}  // namespace
}  // namespace ears
