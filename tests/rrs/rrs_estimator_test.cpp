// Stochastic rounding and the RRS estimator (paper Eqs. 9-10) are unbiased; the toy
// problem's variance model matches the simulated estimator where it is exact, and with the
// rounding term (RrsMode::JointWithRounding) also for fractional splitting factors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "rrs/fixed_point.h"
#include "rrs/stochastic_rounding.h"
#include "support/statistics.h"

namespace ears {
namespace {

// Family-wise level 1e-4 over all z-tests in this file.
constexpr int kTestCount = 19;
const double kLevel = test::sidakLevel(1e-4, kTestCount);

TEST(StochasticRounding, MeanIsTheRealFactor) {
    Pcg32 rng(7, 11);
    const int n = 200000;
    for (float q : {0.05f, 0.37f, 1.0f, 1.5f, 7.91f}) {
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            const int k = stochasticRound(q, rng.nextFloat());
            ASSERT_TRUE(k == int(std::floor(q)) || k == int(std::floor(q)) + 1);
            sum += k;
        }
        const double frac = q - std::floor(q);
        const double sd = std::sqrt(frac * (1 - frac) / n);
        if (sd == 0) {
            EXPECT_EQ(sum / n, q);
            continue;
        }
        const double z = (sum / n - q) / sd;
        EXPECT_GT(test::twoSidedNormalP(z), kLevel) << "q = " << q << ", z = " << z;
    }
    EXPECT_EQ(stochasticRound(0.0f, 0.99f), 0);
    EXPECT_EQ(stochasticRound(-1.0f, 0.5f), 0);
    EXPECT_EQ(stochasticRound(NAN, 0.5f), 0);
}

ToyStratum bernoulli(double width, double g, double a, double b, double cost) {
    ToyStratum s;
    s.probability = width;
    s.prefixWeight = g;
    s.suffixMean = a * b;
    s.suffixVariance = a * a * b * (1 - b);
    s.suffixCost = cost;
    return s;
}

struct Toy {
    ToyProblem problem;
    std::vector<double> a, b;  // suffix h = a for y < b
};

Toy makeToy() {
    Toy t;
    const double w[3] = {0.2, 0.5, 0.3}, g[3] = {4.0, 1.0, 0.2};
    t.a = {10.0, 0.6, 2.0};
    t.b = {0.1, 0.9, 0.3};
    for (int k = 0; k < 3; ++k)
        t.problem.strata.push_back(bernoulli(w[k], g[k], t.a[k], t.b[k], 1.0));
    return t;
}

// One sample of the nested RRS estimator: prefix stratum by its probability, then
// r(s) suffix samples, each divided by the real factor s.
double sampleEstimator(const Toy& t, const std::vector<double>& s, Pcg32& rng) {
    double u = rng.nextDouble();
    size_t k = 0;
    while (k + 1 < t.problem.strata.size() && u >= t.problem.strata[k].probability)
        u -= t.problem.strata[k++].probability;
    const int n = stochasticRound(float(s[k]), rng.nextFloat());
    double sum = 0;
    for (int j = 0; j < n; ++j) sum += rng.nextDouble() < t.b[k] ? t.a[k] : 0.0;
    return t.problem.strata[k].prefixWeight * sum / s[k];
}

TEST(RrsEstimator, UnbiasedForRealFactors) {
    const Toy t = makeToy();
    const double truth = toyIntegral(t.problem);
    const std::vector<std::vector<double>> configs = {
        {1, 1, 1}, {8.535, 0.4049, 0.08997}, {0.05, 20, 2.5}, {3.3, 0.7, 1.0}};
    Pcg32 rng(3, 5);
    for (const auto& s : configs) {
        const int n = 300000;
        std::vector<double> values(n);
        for (int i = 0; i < n; ++i) values[i] = sampleEstimator(t, s, rng);
        const test::MeanEstimate m = test::meanAndError(values);
        const double z = (m.mean - truth) / m.standardError;
        EXPECT_GT(test::twoSidedNormalP(z), kLevel)
            << "factors " << s[0] << "," << s[1] << "," << s[2] << ": mean " << m.mean << " vs "
            << truth << ", z = " << z;
    }
}

// The sample variance of n draws of the estimator, and its standard error
// sqrt((m4 - m2^2) / n) from the fourth central moment.
struct VarianceEstimate {
    double variance, standardError;
};
VarianceEstimate simulatedVariance(const Toy& t, const std::vector<double>& s, int n, Pcg32& rng) {
    std::vector<double> values(static_cast<size_t>(n));
    double sum = 0;
    for (double& v : values) sum += v = sampleEstimator(t, s, rng);
    const double mean = sum / n;
    double m2 = 0, m4 = 0;
    for (double v : values) {
        const double d2 = (v - mean) * (v - mean);
        m2 += d2;
        m4 += d2 * d2;
    }
    m2 /= n;
    m4 /= n;
    return {m2, std::sqrt((m4 - m2 * m2) / n)};
}

// Where the rounding is exact (integer splitting factors, survival probabilities <= 1) the
// joint variance model of Eqs. 25-26 is the estimator's true variance.
TEST(RrsEstimator, VarianceModelMatchesSimulation) {
    const Toy t = makeToy();
    const std::vector<std::vector<double>> configs = {{3, 0.4, 0.1}, {1, 1, 1}, {2, 5, 0.25}};
    Pcg32 rng(17, 19);
    for (const auto& s : configs) {
        const auto [m2, se] = simulatedVariance(t, s, 400000, rng);
        const double predicted = toyVariance(t.problem, s, RrsMode::Joint);
        const double z = (m2 - predicted) / se;
        EXPECT_GT(test::twoSidedNormalP(z), kLevel)
            << "factors " << s[0] << "," << s[1] << "," << s[2] << ": variance " << m2
            << " vs model " << predicted << ", z = " << z;
    }
}

// Fractional splitting factors: the estimator's variance is the paper's model plus the
// variance of the random number of continuations, E[w^2 H^2 f (1 - f) / s^2]
// (RrsMode::JointWithRounding). The paper's model alone is rejected for the same samples,
// so the comparison can tell the two apart.
TEST(RrsEstimator, RoundingVarianceOfFractionalSplitting) {
    // One prefix stratum (no prefix variance) with a smooth suffix (mean 0.9, relative
    // variance 1/9), where the rounding term is of the order of the splitting term.
    Toy t;
    t.a = {1.0};
    t.b = {0.9};
    t.problem.strata = {bernoulli(1.0, 1.0, 1.0, 0.9, 1.0)};
    const std::vector<std::vector<double>> configs = {{1.5}, {2.3}, {4.75}};
    Pcg32 rng(23, 29);
    for (const auto& s : configs) {
        const auto [m2, se] = simulatedVariance(t, s, 400000, rng);
        const double withRounding = toyVariance(t.problem, s, RrsMode::JointWithRounding);
        const double z = (m2 - withRounding) / se;
        EXPECT_GT(test::twoSidedNormalP(z), kLevel)
            << "factor " << s[0] << ": variance " << m2 << " vs model with rounding "
            << withRounding << ", z = " << z;
        const double paper = toyVariance(t.problem, s, RrsMode::Joint);
        EXPECT_GT(std::fabs(m2 - paper) / se, 10.0)
            << "the paper's model " << paper << " is not told apart from " << m2;
    }
}

}  // namespace
}  // namespace ears
