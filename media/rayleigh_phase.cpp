#include "media/rayleigh_phase.h"

#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "media/phase_direction.h"

namespace ears {

float RayleighPhase::eval(const Vec3& wo, const Vec3& wi) const {
    const double mu = std::clamp(-double(dot(wo, wi)), -1.0, 1.0);
    return static_cast<float>(cosineDensity(mu) / (2.0 * 3.14159265358979323846));
}

double RayleighPhase::sampleCosine(double u) {
    // CDF(mu) = 3/8 (mu + mu^3 / 3) + 1/2 = u  <=>  mu^3 + 3 mu = q with q = 8 u - 4.
    // Cardano: mu = A - 1 / A with A^3 = q / 2 + sqrt(q^2 / 4 + 1). The CDF is odd about
    // u = 1/2, so solve for |q| (no cancellation in A^3) and restore the sign.
    const double q = 8.0 * u - 4.0;
    const double h = 0.5 * std::fabs(q);
    const double a = std::cbrt(h + std::sqrt(h * h + 1.0));
    const double mu = a - 1.0 / a;
    return std::clamp(q < 0 ? -mu : mu, -1.0, 1.0);
}

PhaseSample RayleighPhase::sample(const Vec3& wo, Vec2 u) const {
    const double mu = sampleCosine(u.x);
    PhaseSample s;
    s.wi = directionFromScatteringCosine(wo, mu, u.y);
    s.pdf = static_cast<float>(cosineDensity(mu) / (2.0 * 3.14159265358979323846));
    s.weight = 1.0f;
    return s;
}

}  // namespace ears
