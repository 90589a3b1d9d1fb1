#include "media/phase_function.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/frame.h"
#include "core/math.h"
#include "core/warp.h"
#include "media/phase_direction.h"

namespace ears {

namespace {

// Below this |g| HG is treated as isotropic: the inverse CDF divides by g and would lose
// digits, and the difference from isotropic is O(g) < 1e-6 relative.
constexpr float kIsotropicG = 1e-6f;

}  // namespace

PhaseSample IsotropicPhase::sample(const Vec3&, Vec2 u) const {
    PhaseSample s;
    s.wi = squareToUniformSphere(u);
    s.pdf = kInvFourPi;
    s.weight = 1.0f;
    return s;
}

HenyeyGreenstein::HenyeyGreenstein(float g) : g_(std::fabs(g) < kIsotropicG ? 0.0f : g) {
    if (!(g > -1.0f && g < 1.0f))
        throw std::invalid_argument("Henyey-Greenstein g must lie in (-1, 1), got " +
                                    std::to_string(g));
}

double HenyeyGreenstein::density(double g, double mu) {
    mu = std::clamp(mu, -1.0, 1.0);
    // 1 + g^2 - 2 g mu, written as a sum of non-negative terms: for g >= 0 it is
    // (1 - g)^2 + 2 g (1 - mu), for g < 0 it is (1 + g)^2 - 2 g (1 + mu). The naive form
    // loses all digits near the peak when |g| -> 1.
    const double denom =
        g >= 0 ? sqr(1.0 - g) + 2.0 * g * (1.0 - mu) : sqr(1.0 + g) - 2.0 * g * (1.0 + mu);
    const double oneMinusG2 = (1.0 - g) * (1.0 + g);
    return oneMinusG2 / (4.0 * 3.14159265358979323846 * denom * std::sqrt(denom));
}

double HenyeyGreenstein::sampleCosine(double g, double u) {
    if (g == 0) return std::clamp(1.0 - 2.0 * u, -1.0, 1.0);
    // Inverting the CDF of mu: s = (1 - g^2) / (1 - g + 2 g u) runs from 1 + g (u = 0) to
    // 1 - g (u = 1) and mu = (1 + g^2 - s^2) / (2 g). In double precision the cancellation
    // in the numerator costs at most ~1e-10 absolute for |g| >= 1e-6.
    const double s = (1.0 - g) * (1.0 + g) / (1.0 - g + 2.0 * g * u);
    const double mu = (1.0 + g * g - s * s) / (2.0 * g);
    return std::clamp(mu, -1.0, 1.0);
}

float HenyeyGreenstein::eval(const Vec3& wo, const Vec3& wi) const {
    // 1 -/+ mu from the length of wo +/- wi (unit vectors): |wo + wi|^2 / 2 = 1 + dot(wo, wi)
    // = 1 - mu keeps its relative precision at the forward peak where 1 - dot(...) in float
    // would round to a few ulps.
    if (g_ == 0) return kInvFourPi;
    const double sx = double(wo.x) + (g_ >= 0 ? double(wi.x) : -double(wi.x));
    const double sy = double(wo.y) + (g_ >= 0 ? double(wi.y) : -double(wi.y));
    const double sz = double(wo.z) + (g_ >= 0 ? double(wi.z) : -double(wi.z));
    const double w = std::min(2.0, 0.5 * (sx * sx + sy * sy + sz * sz));  // 1 - sign(g) mu
    const double g = g_;
    const double denom = g >= 0 ? sqr(1.0 - g) + 2.0 * g * w : sqr(1.0 + g) - 2.0 * g * w;
    const double oneMinusG2 = (1.0 - g) * (1.0 + g);
    return static_cast<float>(oneMinusG2 /
                              (4.0 * 3.14159265358979323846 * denom * std::sqrt(denom)));
}

PhaseSample HenyeyGreenstein::sample(const Vec3& wo, Vec2 u) const {
    const double mu = sampleCosine(g_, u.x);
    PhaseSample s;
    s.wi = directionFromScatteringCosine(wo, mu, u.y);
    // The pdf comes from the sampled cosine itself, not from re-evaluating dot(wo, wi):
    // near a sharp peak the float round trip through a direction would perturb it.
    s.pdf = static_cast<float>(density(g_, mu));
    s.weight = 1.0f;
    return s;
}

}  // namespace ears
