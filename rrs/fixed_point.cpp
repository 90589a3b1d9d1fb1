#include "rrs/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ears {

double toyIntegral(const ToyProblem& problem) {
    double integral = 0;
    for (const ToyStratum& s : problem.strata)
        integral += s.probability * s.prefixWeight * s.suffixMean;
    return integral;
}

namespace {

// Variance of the prefix estimator with the exact nested value, V_X (Eq. 17).
double prefixVariance(const ToyProblem& problem) {
    double second = 0;
    for (const ToyStratum& s : problem.strata)
        second += s.probability * sqr(s.prefixWeight * s.suffixMean);
    return second - sqr(toyIntegral(problem));
}

double splitTerm(const ToyStratum& s) { return sqr(s.prefixWeight) * s.suffixVariance; }
double rouletteTerm(const ToyStratum& s) {
    return sqr(s.prefixWeight) * (s.suffixVariance + sqr(s.suffixMean));
}

}  // namespace

double toyVariance(const ToyProblem& problem, const std::vector<double>& factors, RrsMode mode) {
    double v = prefixVariance(problem);
    for (size_t k = 0; k < problem.strata.size(); ++k) {
        const ToyStratum& s = problem.strata[k];
        const bool joint = mode == RrsMode::Joint || mode == RrsMode::JointWithRounding;
        const bool split = mode == RrsMode::Splitting || (joint && factors[k] > 1);
        if (split) {
            v += s.probability * splitTerm(s) / factors[k];
            if (mode == RrsMode::JointWithRounding) {
                const double f = factors[k] - std::floor(factors[k]);
                v += s.probability * sqr(s.prefixWeight * s.suffixMean) * f * (1 - f) /
                     sqr(factors[k]);
            }
        } else
            v +=
                s.probability * (rouletteTerm(s) / factors[k] - sqr(s.prefixWeight * s.suffixMean));
    }
    return v;
}

double toyCost(const ToyProblem& problem, const std::vector<double>& factors) {
    double c = problem.prefixCost;
    for (size_t k = 0; k < problem.strata.size(); ++k)
        c += problem.strata[k].probability * factors[k] * problem.strata[k].suffixCost;
    return c;
}

std::vector<double> toyFixedPointStep(const ToyProblem& problem, const std::vector<double>& factors,
                                      RrsMode mode) {
    const double global =
        std::sqrt(toyCost(problem, factors) / toyVariance(problem, factors, mode));
    std::vector<double> next(factors.size());
    for (size_t k = 0; k < factors.size(); ++k) {
        const ToyStratum& s = problem.strata[k];
        const double gammaS = std::sqrt(splitTerm(s) / s.suffixCost) * global;
        const double gammaR = std::sqrt(rouletteTerm(s) / s.suffixCost) * global;
        switch (mode) {
            case RrsMode::Splitting:
                next[k] = gammaS;
                break;
            case RrsMode::RussianRoulette:
                next[k] = combineRrs(gammaS, gammaR, false);
                break;
            case RrsMode::Joint:
                next[k] = combineRrs(gammaS, gammaR, true);
                break;
            case RrsMode::JointWithRounding:
                next[k] = gammaS > 1 ? roundingAwareSplit(gammaS * gammaS, gammaR * gammaR, 0.0,
                                                          std::numeric_limits<double>::infinity())
                                     : combineRrs(gammaS, gammaR, true);
                break;
        }
    }
    return next;
}

ToyIterationResult iterateToyFixedPoint(const ToyProblem& problem, std::vector<double> initial,
                                        RrsMode mode, int maxIterations, double tolerance) {
    ToyIterationResult result;
    result.factors = std::move(initial);
    for (int i = 0; i < maxIterations; ++i) {
        std::vector<double> next = toyFixedPointStep(problem, result.factors, mode);
        double change = 0;
        for (size_t k = 0; k < next.size(); ++k)
            change = std::max(change, std::fabs(next[k] - result.factors[k]) /
                                          std::max(std::fabs(next[k]), 1e-300));
        result.factors = std::move(next);
        result.iterations = i + 1;
        if (change < tolerance) {
            result.converged = true;
            break;
        }
    }
    return result;
}

}  // namespace ears
