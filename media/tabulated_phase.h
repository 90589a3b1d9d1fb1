// A phase function given as a table over the scattering cosine (Mitsuba 3's `tabphase`):
// values at mu = -1 ... 1, regularly spaced (mu = 1 is forward scattering), linearly
// interpolated and normalised to integrate to 1 over the sphere. Sampled exactly: a
// segment by its mass, then mu by inverting the linear density within it.
#pragma once

#include <vector>

#include "media/phase_function.h"

namespace ears {

class TabulatedPhase final : public PhaseFunction {
public:
    // Throws std::invalid_argument unless there are >= 2 finite, non-negative values with
    // a positive integral.
    explicit TabulatedPhase(std::vector<double> values);
    float eval(const Vec3& wo, const Vec3& wi) const override;
    PhaseSample sample(const Vec3& wo, Vec2 u) const override;
    float meanCosine() const override { return meanCosine_; }
    std::string name() const override { return "tabphase"; }

    // Normalised density of mu over [-1, 1].
    double cosineDensity(double mu) const;
    // Inverse CDF of mu for a uniform number u in [0, 1).
    double sampleCosine(double u) const;

private:
    std::vector<double> density_;  // table values divided by their integral over mu
    std::vector<double> cdf_;      // cdf_[i] = P(mu < mu_i); cdf_.back() == 1
    double step_ = 0;              // spacing of the table in mu
    float meanCosine_ = 0;
};

}  // namespace ears
