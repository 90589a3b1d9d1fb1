// Rayleigh scattering by particles much smaller than the wavelength (Mitsuba 3's
// `rayleigh`): p(mu) = 3 / (16 pi) (1 + mu^2) in the scattering cosine mu, symmetric
// between forward and backward scattering. Sampled exactly by inverting the cubic CDF.
#pragma once

#include "media/phase_function.h"

namespace ears {

class RayleighPhase final : public PhaseFunction {
public:
    float eval(const Vec3& wo, const Vec3& wi) const override;
    PhaseSample sample(const Vec3& wo, Vec2 u) const override;
    float meanCosine() const override { return 0.0f; }
    std::string name() const override { return "rayleigh"; }

    // Density of mu over [-1, 1] (it integrates to 1 there; per steradian divide by 2 pi).
    static double cosineDensity(double mu) { return 0.375 * (1.0 + mu * mu); }
    // Inverse CDF of mu for a uniform number u in [0, 1).
    static double sampleCosine(double u);
};

}  // namespace ears
