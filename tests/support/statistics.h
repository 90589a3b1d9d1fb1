// Statistical helpers for tests: chi-square goodness of fit, normal and chi-square tail
// probabilities, Sidak-corrected significance levels. Header-only, used by every room.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace ears::test {

// Regularized lower incomplete gamma P(a, x) (series / continued fraction, Numerical
// Recipes' split at x = a + 1).
inline double regularizedGammaP(double a, double x) {
    if (x <= 0) return 0.0;
    const double lnGammaA = std::lgamma(a);
    if (x < a + 1) {
        double sum = 1.0 / a, term = sum;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
        }
        return sum * std::exp(-x + a * std::log(x) - lnGammaA);
    }
    // Lentz's continued fraction for Q(a, x).
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::fabs(del - 1) < 1e-15) break;
    }
    return 1.0 - std::exp(-x + a * std::log(x) - lnGammaA) * h;
}

// P(X >= x) for X ~ chi-square with `dof` degrees of freedom.
inline double chiSquareSurvival(double x, double dof) {
    return 1.0 - regularizedGammaP(dof / 2.0, x / 2.0);
}

// Regularized incomplete beta I_x(a, b) by Lentz's continued fraction (Numerical Recipes'
// betacf), with the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) for fast convergence.
inline double regularizedBeta(double a, double b, double x) {
    if (x <= 0) return 0.0;
    if (x >= 1) return 1.0;
    if (x > (a + 1) / (a + b + 2)) return 1.0 - regularizedBeta(b, a, 1 - x);
    const double lnFront =
        std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
    double c = 1, d = 1 - (a + b) * x / (a + 1);
    if (std::fabs(d) < 1e-300) d = 1e-300;
    d = 1 / d;
    double h = d;
    for (int m = 1; m < 10000; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
        d = 1 + aa * d;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = 1 + aa / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        h *= d * c;
        aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
        d = 1 + aa * d;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = 1 + aa / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::fabs(del - 1) < 1e-15) break;
    }
    return std::exp(lnFront) * h / a;
}

// Two-sided p-value of Student's t with `dof` degrees of freedom (for means estimated from
// a few independent runs, where the normal approximation is anti-conservative).
inline double twoSidedStudentP(double t, double dof) {
    return regularizedBeta(dof / 2.0, 0.5, dof / (dof + t * t));
}

// Two-sided p-value of a standard normal z score.
inline double twoSidedNormalP(double z) { return std::erfc(std::fabs(z) / std::sqrt(2.0)); }

// Per-test level so that `count` independent tests have family-wise level `alpha`.
inline double sidakLevel(double alpha, double count) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / count);
}

struct ChiSquareResult {
    double statistic = 0;
    int dof = 0;
    double pValue = 1;
    std::string message;
};

// Pearson's chi-square test of observed counts against expected counts (same total).
// Cells with expected count below `minExpected` are pooled together, as in Mitsuba's and
// pbrt's BSDF tests, so the chi-square approximation holds.
inline ChiSquareResult chiSquareTest(const std::vector<double>& observed,
                                     const std::vector<double>& expected,
                                     double minExpected = 5.0) {
    std::vector<size_t> order(expected.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    ChiSquareResult r;
    double pooledObs = 0, pooledExp = 0;
    int cells = 0;
    for (size_t idx : order) {
        const double e = expected[idx], o = observed[idx];
        if (e == 0) {
            if (o > 0) {
                r.message = "observed samples in a cell with zero expected probability";
                r.pValue = 0;
                return r;
            }
            continue;
        }
        if (e < minExpected) {
            pooledObs += o;
            pooledExp += e;
            continue;
        }
        r.statistic += (o - e) * (o - e) / e;
        ++cells;
    }
    if (pooledExp > 0) {
        if (pooledExp < minExpected && cells > 0) {
            // Too small to stand alone: fold it into the statistic as one more cell anyway
            // (conservative: it only adds to the statistic).
        }
        r.statistic += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
        ++cells;
    }
    r.dof = cells - 1;
    r.pValue = r.dof > 0 ? chiSquareSurvival(r.statistic, r.dof) : 1.0;
    r.message = "chi2 = " + std::to_string(r.statistic) + ", dof = " + std::to_string(r.dof) +
                ", p = " + std::to_string(r.pValue);
    return r;
}

// Mean and standard error of a sample.
struct MeanEstimate {
    double mean = 0;
    double standardError = 0;
};

inline MeanEstimate meanAndError(const std::vector<double>& values) {
    MeanEstimate m;
    if (values.empty()) return m;
    double sum = 0, sum2 = 0;
    for (double v : values) {
        sum += v;
        sum2 += v * v;
    }
    const double n = static_cast<double>(values.size());
    m.mean = sum / n;
    const double var = std::max(0.0, (sum2 - sum * sum / n) / std::max(1.0, n - 1));
    m.standardError = std::sqrt(var / n);
    return m;
}

}  // namespace ears::test
