// The participating-medium interface the integrator and the tracking estimators use.
//
// A medium is described per world point by absorption sigma_a, scattering sigma_s (RGB,
// per world unit) and emitted radiance Le; the emission source term of the RTE is
// sigma_a * Le (pbrt-v4's convention, so a black-body "fire" grid is a radiance). The
// phase function is the same everywhere in a medium. For free-flight sampling a medium
// supplies majorants: along any ray, segments on which sigma_t = sigma_a + sigma_s is
// bounded above (and below, for residual ratio tracking) by constants.
//
// Rays passed to media have unit-length directions: distances t are world distances.
#pragma once

#include <memory>
#include <string>

#include "core/rgb.h"
#include "core/vec.h"
#include "media/majorant_grid.h"
#include "media/phase_function.h"

namespace ears {

// What a medium is at one point.
struct MediumSample {
    Rgb sigmaA, sigmaS;
    Rgb Le;  // emitted radiance; zero unless the medium is emissive
    Rgb sigmaT() const { return sigmaA + sigmaS; }
};

// The concrete medium classes. Hot loops dispatch on this once per ray segment
// (visitMedium, media/medium_dispatch.h) so that lookups inside them are direct calls.
enum class MediumKind { Homogeneous, Grid };

// A new medium class needs a MediumKind of its own and a case in visitMedium.
class Medium {
public:
    virtual ~Medium() = default;

    MediumKind kind() const { return kind_; }

    virtual std::string typeName() const = 0;
    // Homogeneous media have a single closed-form majorant segment and never touch a grid.
    virtual bool isHomogeneous() const = 0;
    // False means Le is zero everywhere: integrators skip emission lookups.
    virtual bool isEmissive() const = 0;
    // Coefficients and emission at a world point (0 outside a grid's support).
    virtual MediumSample at(const Vec3& p) const = 0;
    // Majorant segments over [tMin, tMax] of the world ray `ray` (ray.tMin/tMax ignored).
    virtual MajorantIterator majorants(const Ray& ray, float tMin, float tMax) const = 0;
    // World-space region where sigma_t can be non-zero (infinite for homogeneous media).
    virtual Bounds3 bounds() const = 0;

    const PhaseFunction& phase() const { return *phase_; }
    const PhaseRef& phaseRef() const { return phase_; }

    Rgb sigmaA(const Vec3& p) const { return at(p).sigmaA; }
    Rgb sigmaS(const Vec3& p) const { return at(p).sigmaS; }
    Rgb Le(const Vec3& p) const { return isEmissive() ? at(p).Le : Rgb(0.0f); }

protected:
    Medium(MediumKind kind, PhaseRef phase) : kind_(kind), phase_(std::move(phase)) {}

private:
    MediumKind kind_;
    PhaseRef phase_;
};

using MediumRef = std::shared_ptr<const Medium>;

}  // namespace ears
