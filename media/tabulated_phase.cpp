#include "media/tabulated_phase.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "media/phase_direction.h"

namespace ears {

namespace {
constexpr double kTwoPiD = 2.0 * 3.14159265358979323846;
}

TabulatedPhase::TabulatedPhase(std::vector<double> values) : density_(std::move(values)) {
    const size_t n = density_.size();
    if (n < 2) throw std::invalid_argument("a tabulated phase function needs at least 2 values");
    for (double v : density_)
        if (!(v >= 0) || !std::isfinite(v))
            throw std::invalid_argument("tabulated phase values must be finite and >= 0, got " +
                                        std::to_string(v));
    step_ = 2.0 / double(n - 1);
    cdf_.assign(n, 0.0);
    double mass = 0, moment = 0;
    for (size_t i = 0; i + 1 < n; ++i) {
        const double a = density_[i], b = density_[i + 1];
        const double mu0 = -1.0 + step_ * double(i), mu1 = mu0 + step_;
        mass += 0.5 * (a + b) * step_;
        // Integral of mu * (linear density) over the segment.
        moment += step_ * (a * (2 * mu0 + mu1) + b * (mu0 + 2 * mu1)) / 6.0;
        cdf_[i + 1] = mass;
    }
    if (!(mass > 0)) throw std::invalid_argument("tabulated phase values are all zero");
    for (double& v : density_) v /= mass;
    for (double& c : cdf_) c /= mass;
    cdf_.back() = 1.0;
    meanCosine_ = static_cast<float>(moment / mass);
}

double TabulatedPhase::cosineDensity(double mu) const {
    const double x = (std::clamp(mu, -1.0, 1.0) + 1.0) / step_;
    const size_t i = std::min(size_t(x), density_.size() - 2);
    const double t = x - double(i);
    return (1.0 - t) * density_[i] + t * density_[i + 1];
}

double TabulatedPhase::sampleCosine(double u) const {
    // The segment whose CDF interval holds u (segments of zero mass are never chosen).
    size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
    i = std::clamp<size_t>(i, 1, cdf_.size() - 1) - 1;
    const double segment = cdf_[i + 1] - cdf_[i];
    const double v = segment > 0 ? std::clamp((u - cdf_[i]) / segment, 0.0, 1.0) : 0.5;
    // Linear density a (1 - t) + b t on t in [0, 1]: CDF(t) = v solved in the form that
    // needs no division by b - a.
    const double a = density_[i], b = density_[i + 1];
    const double root = std::sqrt((1.0 - v) * a * a + v * b * b);
    const double t = a + root > 0 ? v * (a + b) / (a + root) : v;
    return std::clamp(-1.0 + step_ * (double(i) + std::clamp(t, 0.0, 1.0)), -1.0, 1.0);
}

float TabulatedPhase::eval(const Vec3& wo, const Vec3& wi) const {
    return static_cast<float>(cosineDensity(-double(dot(wo, wi))) / kTwoPiD);
}

PhaseSample TabulatedPhase::sample(const Vec3& wo, Vec2 u) const {
    const double mu = sampleCosine(u.x);
    PhaseSample s;
    s.wi = directionFromScatteringCosine(wo, mu, u.y);
    s.pdf = static_cast<float>(cosineDensity(mu) / kTwoPiD);
    s.weight = 1.0f;
    return s;
}

}  // namespace ears
