// Phase functions: the angular distribution of light scattered at a point in a medium.
//
// Direction convention (the same as pbrt-v4 and Mitsuba 3): both `wo` and `wi` point AWAY
// from the scattering point. `wo` points towards the previous path vertex, i.e. where the
// scattered light goes; `wi` points towards where the light comes from. Light therefore
// travels along -wi before and along wo after the scattering event, and the scattering
// angle theta satisfies cos(theta) = dot(-wi, wo). For Henyey-Greenstein, g > 0 (forward
// scattering) means light tends to keep its direction: wi near -wo.
//
// Isotropic and Henyey-Greenstein live here; Rayleigh, tabulated and blended phase
// functions in their own files. All are sampled exactly, so pdf == value and weights are 1.
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "core/vec.h"

namespace ears {

struct PhaseSample {
    Vec3 wi;              // sampled incident direction (unit, away from the point)
    float weight = 0.0f;  // value / pdf (1 for exactly sampled phase functions)
    float pdf = 0.0f;     // solid-angle density of wi
};

class PhaseFunction {
public:
    virtual ~PhaseFunction() = default;

    // Phase function value p(wo, wi) per steradian; it integrates to 1 over wi.
    virtual float eval(const Vec3& wo, const Vec3& wi) const = 0;
    // Density with which sample() produces wi.
    virtual float pdf(const Vec3& wo, const Vec3& wi) const { return eval(wo, wi); }
    // Samples wi given wo from two uniform numbers in [0, 1).
    virtual PhaseSample sample(const Vec3& wo, Vec2 u) const = 0;
    // Mean cosine of the scattering angle (0 for isotropic, g for Henyey-Greenstein).
    virtual float meanCosine() const = 0;
    // How far from isotropic the function is, in [0, 1], for choosing the resolution of
    // direction bins: |mean cosine| for one lobe; a mixture reports its most peaked lobe
    // (a blend of g = 0.9 and g = -0.9 has mean cosine 0 but two sharp lobes).
    virtual float anisotropy() const { return std::fabs(meanCosine()); }
    virtual std::string name() const = 0;
};

class IsotropicPhase final : public PhaseFunction {
public:
    float eval(const Vec3&, const Vec3&) const override { return kInvFourPi; }
    PhaseSample sample(const Vec3& wo, Vec2 u) const override;
    float meanCosine() const override { return 0.0f; }
    std::string name() const override { return "isotropic"; }
};

// Henyey-Greenstein with asymmetry g in (-1, 1). Values are computed in double precision
// from forms without cancellation so that |g| up to 0.9999 stays accurate.
class HenyeyGreenstein final : public PhaseFunction {
public:
    // Throws std::invalid_argument unless -1 < g < 1.
    explicit HenyeyGreenstein(float g);
    float eval(const Vec3& wo, const Vec3& wi) const override;
    PhaseSample sample(const Vec3& wo, Vec2 u) const override;
    float meanCosine() const override { return g_; }
    std::string name() const override { return "hg"; }
    float g() const { return g_; }

    // The HG density as a function of the scattering cosine mu = cos(theta) = -dot(wo, wi).
    static double density(double g, double mu);
    // Inverse CDF of mu for a uniform number u in [0, 1).
    static double sampleCosine(double g, double u);

private:
    float g_;
};

using PhaseRef = std::shared_ptr<const PhaseFunction>;

}  // namespace ears
