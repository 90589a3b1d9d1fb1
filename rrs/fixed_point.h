// The efficiency-aware RRS factor: one step of the fixed-point iteration of Rath et al.
// 2022 (Sec. 4, Eqs. 21, 24, 27, 29, 32), and the paper's 2D toy problem (Sec. 4, Fig. 2)
// on which the iteration can be checked against a brute-force minimizer.
#pragma once

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <vector>

#include "core/rgb.h"
#include "rrs/rrs_params.h"

namespace ears {

// Allowed range of a learned factor (paper Sec. 5.1: (0.05, 20)).
struct RrsClamp {
    float minFactor = 0.05f;
    float maxFactor = 20.0f;
};

// Eq. 27: take the splitting value when it asks for splitting, otherwise the roulette
// value capped at one (q = 1 covers "neither RR nor splitting is optimal"). Without
// splitting (the RR-only variants) only the roulette branch exists.
inline double combineRrs(double gammaSplit, double gammaRoulette, bool allowSplitting) {
    if (allowSplitting && gammaSplit > 1.0) return gammaSplit;
    return gammaRoulette < 1.0 ? gammaRoulette : 1.0;
}

// The splitting factor under SplitRounding::Modelled. EARS' factor minimises, to first order
// in the vertex's share of the image's variance V and cost C, V(q) / V + C(q) / C, i.e.
// (divided by the cost term) G(q) = qS^2 / q + q. With the rounding term that is
//   G(q) = qS^2 / q + K f (1 - f) / q^2 + q,  K = qR^2 - qS^2 (T^2 E[Lr]^2 / cost scaled as
// qS^2 is; with the within-vertex variance, E over the bin of each vertex's mean squared),
// which is zero at integers and penalises fractional q in between, the more the less
// Lr varies about its mean. Candidates: qS and the integers either side of it, whose best
// comes within 1 % of G's minimum where qS alone can be far above it (EarsFactor.
// RoundingAwareSplitting; docs/rrs.md). Called when qS^2 > 1; lo <= 1 <= hi not required
// (candidates are clamped into [max(lo, 1), hi]).
template <class Real>
inline Real roundingAwareSplit(Real qS2, Real qR2, Real lo, Real hi) {
    const Real K = std::max(qR2 - qS2, Real(0));
    const Real lower = std::max(lo, Real(1));
    const auto objective = [&](Real q) {
        const Real f = q - std::floor(q);
        return qS2 / q + K * f * (Real(1) - f) / (q * q) + q;
    };
    const Real qS = std::sqrt(qS2);
    Real best = std::clamp(qS, lower, hi), bestG = objective(best);
    for (const Real q : {std::floor(qS), std::floor(qS) + Real(1)}) {
        const Real c = std::clamp(q, lower, hi);
        const Real g = objective(c);
        if (g < bestG) best = c, bestG = g;
    }
    return best;
}

// Eq. 32 with the authors' per-bin factors: factorS_c = Var[Lr_c] / E[cost] and
// factorR_c = E[Lr_c^2] / E[cost] (per continuation), T_c the relative prefix weight
// throughput_c x the pixel's relative-error scale (relativeErrorScale, rrs/image_statistics.h),
// imageFactor = sqrt(C / V) of the image.
//   qS = sqrt(mean_c T_c^2 factorS_c) * imageFactor, qR the same with factorR,
//   q = qS if qS > 1 (and splitting allowed), else min(qR, 1); then clamped. With
//   SplitRounding::Modelled a splitting q is roundingAwareSplit()'s instead of qS.
// Inputs that carry no decision (NaN anywhere, or 0 * inf) give the neutral factor 1
// clamped to the range.
//
// The reference evaluation, in double so that huge prefix weights do not overflow.
inline float earsFactorInDouble(const Rgb& relativeWeight, const Rgb& factorR, const Rgb& factorS,
                                double imageFactor, bool allowSplitting, const RrsClamp& clamp,
                                SplitRounding rounding = SplitRounding::Ignored) {
    const double hi = allowSplitting ? clamp.maxFactor : std::min(clamp.maxFactor, 1.0f);
    const double lo = std::min<double>(clamp.minFactor, hi);
    const auto clamped = [&](double q) { return static_cast<float>(std::clamp(q, lo, hi)); };

    double sumS = 0, sumR = 0;
    for (int c = 0; c < 3; ++c) {
        const double t2 = double(relativeWeight[c]) * double(relativeWeight[c]);
        // A channel whose local factor is zero contributes nothing, whatever its weight
        // (avoids 0 * inf for an infinite weight in an unlit channel).
        if (factorS[c] != 0) sumS += t2 * double(factorS[c]);
        if (factorR[c] != 0) sumR += t2 * double(factorR[c]);
    }
    // Compared squared, so at most one square root is taken.
    if (!(imageFactor >= 0)) return clamped(1.0);
    const double scale = imageFactor * imageFactor / 3.0;
    const double qS2 = sumS * scale, qR2 = sumR * scale;
    if (std::isnan(qS2) || std::isnan(qR2)) return clamped(1.0);
    // combineRrs() on the squares: qS if qS > 1 (splitting allowed), else min(qR, 1).
    if (allowSplitting && qS2 > 1.0) {
        if (rounding == SplitRounding::Modelled && std::isfinite(qR2))
            return clamped(roundingAwareSplit(qS2, qR2, lo, hi));
        return clamped(std::sqrt(qS2));
    }
    return clamped(qR2 < 1.0 ? std::sqrt(std::max(qR2, 0.0)) : 1.0);
}

// The same in float where float cannot go wrong, which is almost every vertex (it runs at
// every one; 6.6 against 8.5 ns a call over random inputs, without the double version's
// conversions and zero tests): every weight is 0 or within [1e-15, 1e15], so T^2 neither overflows
// nor underflows; the scale imageFactor^2 / 3 is a normal float (full precision) of at most 1e20;
// and the scaled sums are at most 1e30 (overflow, NaN and 0 * inf fail that test). A product T^2 f
// that still underflows (below 1.2e-38) then adds less than 1.2e-18 to q^2, far below the smallest
// allowed lower clamp squared (1e-12, --splitting-min). Otherwise it defers to
// earsFactorInDouble(). The two agree to float rounding (tests/rrs/policy_test.cpp,
// FloatEvaluationAgreesWithTheDoubleReference).
inline float earsFactor(const Rgb& relativeWeight, const Rgb& factorR, const Rgb& factorS,
                        double imageFactor, bool allowSplitting, const RrsClamp& clamp,
                        SplitRounding rounding = SplitRounding::Ignored) {
    const auto representable = [](float t) { return t == 0.0f || (t >= 1e-15f && t <= 1e15f); };
    const float t0 = relativeWeight[0] * relativeWeight[0],
                t1 = relativeWeight[1] * relativeWeight[1],
                t2 = relativeWeight[2] * relativeWeight[2];
    const float scale = float(imageFactor * imageFactor * (1.0 / 3.0));
    const float qS2 = (t0 * factorS[0] + t1 * factorS[1] + t2 * factorS[2]) * scale;
    const float qR2 = (t0 * factorR[0] + t1 * factorR[1] + t2 * factorR[2]) * scale;
    if (!(representable(relativeWeight[0]) && representable(relativeWeight[1]) &&
          representable(relativeWeight[2]) && imageFactor >= 0 && scale >= FLT_MIN &&
          scale <= 1e20f && qS2 <= 1e30f && qR2 <= 1e30f))
        return earsFactorInDouble(relativeWeight, factorR, factorS, imageFactor, allowSplitting,
                                  clamp, rounding);
    const float hi = allowSplitting ? clamp.maxFactor : std::min(clamp.maxFactor, 1.0f);
    const float lo = std::min(clamp.minFactor, hi);
    if (rounding == SplitRounding::Modelled && allowSplitting && qS2 > 1.0f)
        return std::clamp(roundingAwareSplit(qS2, qR2, lo, hi), lo, hi);
    const float q2 = allowSplitting && qS2 > 1.0f ? qS2 : std::min(qR2, 1.0f);  // Eq. 27
    return std::clamp(std::sqrt(std::max(q2, 0.0f)), lo, hi);
}

// --- the 2D toy problem -----------------------------------------------------------------
// I = int g(x) int h(x, y) dy dx with the prefix domain cut into strata on which the
// prefix weight g/p and the suffix statistics are constant. Each stratum k has
// probability p_k under the prefix density, prefix weight w_k = g/p, suffix estimator
// <H> with mean H_k, variance sigma_k^2 and cost c_k per suffix sample. A prefix costs c0.
struct ToyStratum {
    double probability = 1;
    double prefixWeight = 1;
    double suffixMean = 0;
    double suffixVariance = 0;
    double suffixCost = 1;
};

struct ToyProblem {
    std::vector<ToyStratum> strata;
    double prefixCost = 1;
};

// JointWithRounding: joint RRS whose variance includes that of stochastically rounding a
// splitting factor (SplitRounding::Modelled), and whose fixed point splits by
// roundingAwareSplit(); the other modes treat every splitting factor as exact (the paper).
enum class RrsMode { Splitting, RussianRoulette, Joint, JointWithRounding };

// The integral sum_k p_k w_k H_k.
double toyIntegral(const ToyProblem& problem);
// Variance of the estimator with real factors s_k (Eqs. 16, 22, 25-26): splitting
// V_X + E[w^2 sigma^2 / s]; roulette V_X + E[w^2 (sigma^2 + H^2) / s - (w H)^2]; joint
// uses the splitting branch where s > 1 and the roulette branch elsewhere; joint with
// rounding adds E[w^2 H^2 f (1 - f) / s^2] (f = s - floor(s)) to the splitting branch.
double toyVariance(const ToyProblem& problem, const std::vector<double>& factors, RrsMode mode);
// Expected cost c0 + E[s c] (Eq. 19).
double toyCost(const ToyProblem& problem, const std::vector<double>& factors);
// One fixed-point step for every stratum, all evaluated at the current factors (Eqs. 21,
// 24, 27 with the global factor sqrt(C / V) of Eq. 42c).
std::vector<double> toyFixedPointStep(const ToyProblem& problem, const std::vector<double>& factors,
                                      RrsMode mode);

struct ToyIterationResult {
    std::vector<double> factors;
    int iterations = 0;
    bool converged = false;
};
// Iterates the step from `initial` until the largest relative change is below `tolerance`.
ToyIterationResult iterateToyFixedPoint(const ToyProblem& problem, std::vector<double> initial,
                                        RrsMode mode, int maxIterations = 1000,
                                        double tolerance = 1e-12);

}  // namespace ears
