// The paper's 2D toy problem (Rath et al. 2022, Sec. 4, Fig. 2): the fixed-point iteration
// must converge to the brute-force minimizer of variance x cost, for splitting, RR and the
// joint RRS, from several initial guesses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "rrs/fixed_point.h"

namespace ears {
namespace {

// A product integrand g(x) h(x, y) on [0,1)^2 with x sampled uniformly. g is constant on
// three strata of x; on stratum k the suffix is h(x, y) = a_k for y < b_k, else 0, sampled
// uniformly, so <H> is a scaled Bernoulli: mean a b, variance a^2 b (1 - b).
ToyStratum bernoulliStratum(double width, double g, double a, double b, double cost) {
    ToyStratum s;
    s.probability = width;
    s.prefixWeight = g;  // g / p with p = 1
    s.suffixMean = a * b;
    s.suffixVariance = a * a * b * (1 - b);
    s.suffixCost = cost;
    return s;
}

ToyProblem fig2Problem() {
    ToyProblem p;
    // A bright, noisy region (splitting pays), a dim region with a cheap, smooth suffix,
    // and a dim region with an expensive suffix (roulette pays).
    p.strata = {bernoulliStratum(0.2, 4.0, 10.0, 0.1, 1.0),
                bernoulliStratum(0.5, 1.0, 0.6, 0.9, 1.0),
                bernoulliStratum(0.3, 0.2, 2.0, 0.3, 3.0)};
    p.prefixCost = 1.0;
    return p;
}

double objective(const ToyProblem& p, const std::vector<double>& s, RrsMode mode) {
    return toyVariance(p, s, mode) * toyCost(p, s);
}

// Brute force: a dense logarithmic grid over the domain, then repeated zooming around the
// best grid point. Exhaustive at every stage, no use of derivatives or of the fixed point.
std::vector<double> bruteForceMinimum(const ToyProblem& p, RrsMode mode, double logLo,
                                      double logHi) {
    const size_t k = p.strata.size();
    std::vector<double> lo(k, logLo), hi(k, logHi), best(k, 0.0);
    int points = 121;
    for (int round = 0; round < 12; ++round) {
        double bestValue = INFINITY;
        std::vector<int> idx(k, 0);
        std::vector<double> s(k), logS(k);
        const auto coordinate = [&](size_t d, int i) {
            return lo[d] + (hi[d] - lo[d]) * double(i) / double(points - 1);
        };
        while (true) {
            for (size_t d = 0; d < k; ++d) {
                logS[d] = coordinate(d, idx[d]);
                s[d] = std::exp(logS[d]);
            }
            const double v = objective(p, s, mode);
            if (v < bestValue) {
                bestValue = v;
                best = logS;
            }
            size_t d = 0;
            while (d < k && ++idx[d] == points) idx[d++] = 0;
            if (d == k) break;
        }
        for (size_t d = 0; d < k; ++d) {
            const double cell = (hi[d] - lo[d]) / double(points - 1);
            lo[d] = std::max(logLo, best[d] - 3 * cell);
            hi[d] = std::min(logHi, best[d] + 3 * cell);
        }
        points = 25;
    }
    for (double& v : best) v = std::exp(v);
    return best;
}

void expectConvergesToBruteForce(const ToyProblem& p, RrsMode mode, double logLo, double logHi) {
    const std::vector<double> brute = bruteForceMinimum(p, mode, logLo, logHi);
    const std::vector<std::vector<double>> guesses = {
        {1, 1, 1}, {0.01, 0.01, 0.01}, {50, 50, 50}, {0.05, 20, 1}, {3, 0.2, 7}};
    for (const auto& guess : guesses) {
        const ToyIterationResult r = iterateToyFixedPoint(p, guess, mode, 10000, 1e-13);
        ASSERT_TRUE(r.converged) << "from guess " << guess[0] << "," << guess[1] << "," << guess[2];
        for (size_t k = 0; k < brute.size(); ++k)
            EXPECT_NEAR(r.factors[k], brute[k], 1e-4 * brute[k])
                << "stratum " << k << " from guess " << guess[0] << "," << guess[1] << ","
                << guess[2];
        // The fixed point is at least as efficient as the best grid point.
        EXPECT_LE(objective(p, r.factors, mode), objective(p, brute, mode) * (1 + 1e-9));
    }
}

TEST(ToyProblem, ModelIsConsistent) {
    const ToyProblem p = fig2Problem();
    // Without RRS (s = 1) every mode has the plain nested estimator's variance.
    const std::vector<double> ones(3, 1.0);
    double second = 0;
    for (const auto& s : p.strata)
        second += s.probability * s.prefixWeight * s.prefixWeight *
                  (s.suffixVariance + s.suffixMean * s.suffixMean);
    const double plain = second - std::pow(toyIntegral(p), 2);
    for (RrsMode m :
         {RrsMode::Splitting, RrsMode::RussianRoulette, RrsMode::Joint, RrsMode::JointWithRounding})
        EXPECT_NEAR(toyVariance(p, ones, m), plain, 1e-12 * plain);
    EXPECT_DOUBLE_EQ(toyCost(p, ones), 1.0 + 0.2 + 0.5 + 0.3 * 3.0);
}

TEST(ToyProblem, SplittingConvergesToBruteForce) {
    expectConvergesToBruteForce(fig2Problem(), RrsMode::Splitting, std::log(1e-3), std::log(1e3));
}

TEST(ToyProblem, RouletteConvergesToBruteForce) {
    // Roulette factors are survival probabilities: the domain is (0, 1].
    expectConvergesToBruteForce(fig2Problem(), RrsMode::RussianRoulette, std::log(1e-3), 0.0);
}

TEST(ToyProblem, JointRrsConvergesToBruteForce) {
    const ToyProblem p = fig2Problem();
    expectConvergesToBruteForce(p, RrsMode::Joint, std::log(1e-3), std::log(1e3));
    // The problem exercises both branches: the bright noisy stratum splits, the
    // expensive dim one is rouletted.
    const ToyIterationResult r = iterateToyFixedPoint(p, {1, 1, 1}, RrsMode::Joint);
    EXPECT_GT(r.factors[0], 1.0);
    EXPECT_LT(r.factors[2], 1.0);
}

TEST(ToyProblem, JointRrsAtLeastAsEfficientAsEitherAlone) {
    const ToyProblem p = fig2Problem();
    const auto solve = [&](RrsMode m) {
        const auto r = iterateToyFixedPoint(p, {1, 1, 1}, m);
        return objective(p, r.factors, m);
    };
    const double joint = solve(RrsMode::Joint);
    EXPECT_LE(joint, solve(RrsMode::RussianRoulette) * (1 + 1e-9));
    // Splitting-only allows fractional "splitting" below 1 with the splitting variance,
    // which is not realisable; compare with integer-free splitting restricted to >= 1
    // instead: the joint optimum must beat plain path tracing (s = 1).
    EXPECT_LE(joint, objective(p, {1, 1, 1}, RrsMode::Joint));
}

TEST(ToyProblem, NeutralOptimumWhenNothingPays) {
    // A suffix that is deterministic and cheap relative to the prefix: the RR value is
    // above 1 and the splitting value is 0, so q = 1 is the joint decision.
    ToyProblem p;
    p.strata = {bernoulliStratum(1.0, 1.0, 1.0, 1.0, 0.1)};
    p.strata[0].suffixVariance = 0;
    p.prefixCost = 1;
    // V_X = 0 here, so add prefix variance through a second stratum.
    p.strata[0].probability = 0.5;
    ToyStratum other = p.strata[0];
    other.prefixWeight = 3.0;
    p.strata.push_back(other);
    const ToyIterationResult r = iterateToyFixedPoint(p, {0.3, 5.0}, RrsMode::Joint);
    ASSERT_TRUE(r.converged);
    EXPECT_DOUBLE_EQ(r.factors[0], 1.0);
    EXPECT_DOUBLE_EQ(r.factors[1], 1.0);
}

// A stratum whose suffix barely varies about its mean is where rounding a fractional
// splitting factor costs most: f (1 - f) H^2 / s^2 against sigma^2 / s.
ToyProblem smoothSplittingProblem() {
    ToyProblem p = fig2Problem();
    // Bright, cheap and smooth (relative variance 1/9): the paper's model splits it by about
    // 1.6, where the rounding variance is largest relative to what splitting saves.
    p.strata[1] = bernoulliStratum(0.5, 2.0, 1.0, 0.9, 0.08);
    return p;
}

// With the rounding variance in the model (SplitRounding::Modelled), the fixed point is
// checked against the brute-force minimum of the estimator's true variance x cost. That
// objective is not smooth (its rounding term is zero at integers), and roundingAwareSplit()
// picks among qS and its neighbouring integers rather than solving exactly, so the fixed
// point need only come within 1 % of the brute force (roundingAwareSplit's own worst case
// over random inputs is 0.7 %, docs/rrs.md) and must beat the paper's fixed point, judged
// by the same true objective.
TEST(ToyProblem, RoundingAwareSplittingMinimisesTheTrueVariance) {
    const ToyProblem problems[] = {fig2Problem(), smoothSplittingProblem()};
    for (const ToyProblem& p : problems) {
        const std::vector<double> brute =
            bruteForceMinimum(p, RrsMode::JointWithRounding, std::log(1e-3), std::log(1e3));
        const double best = objective(p, brute, RrsMode::JointWithRounding);
        const ToyIterationResult paper = iterateToyFixedPoint(p, {1, 1, 1}, RrsMode::Joint);
        const double paperTrue = objective(p, paper.factors, RrsMode::JointWithRounding);
        for (const auto& guess :
             std::vector<std::vector<double>>{{1, 1, 1}, {0.05, 20, 1}, {3, 0.2, 7}}) {
            const ToyIterationResult r =
                iterateToyFixedPoint(p, guess, RrsMode::JointWithRounding, 1000, 1e-13);
            const double value = objective(p, r.factors, RrsMode::JointWithRounding);
            EXPECT_TRUE(r.converged);
            EXPECT_LE(value, best * 1.01);
            EXPECT_LE(value, paperTrue);
        }
        if (&p == &problems[1]) {
            // Here the paper's fractional factor costs measurably more than the integer one.
            const ToyIterationResult r =
                iterateToyFixedPoint(p, {1, 1, 1}, RrsMode::JointWithRounding);
            EXPECT_GT(paper.factors[1], 1.2);
            EXPECT_LT(paper.factors[1], 1.8);
            EXPECT_EQ(r.factors[1], 2.0);
            EXPECT_LT(objective(p, r.factors, RrsMode::JointWithRounding), 0.99 * paperTrue);
        }
    }
}

}  // namespace
}  // namespace ears
