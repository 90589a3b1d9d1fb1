// Fresnel equations for dielectric and conductor interfaces, plus the direction helpers
// (mirror reflection and refraction) that go with them. All in the local shading frame.
#pragma once

#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

// Result of the unpolarized dielectric Fresnel equations for light arriving with
// cos(theta_i) relative to a (micro)normal.
struct DielectricFresnel {
    float reflectance = 1;  // F; 1 under total internal reflection
    float cosThetaT = 0;    // signed cosine of the refracted direction (opposite side of cos_i)
    float etaIT = 1;        // relative IOR n_t / n_i along the refracted direction
    float etaTI = 1;        // its inverse
};

// `eta` is interior over exterior IOR; a negative cosThetaI means the direction is inside
// (below the normal), so the interface is crossed from the interior.
DielectricFresnel fresnelDielectric(float cosThetaI, float eta);

// Exact unpolarized reflectance of a conductor with complex IOR eta + i k (relative to the
// exterior medium), per channel. cosThetaI is taken by absolute value.
Rgb fresnelConductor(float cosThetaI, const Rgb& eta, const Rgb& k);

// Hemispherically averaged (cosine-weighted) dielectric reflectance for a relative IOR,
// with the polynomial fits Mitsuba uses (Egan-Hilgeman for eta < 1, d'Eon-Irving
// otherwise), so plastic matches Mitsuba's internal-scattering normalisation.
float fresnelDiffuseReflectance(float eta);

// Mirror of w about the local normal (0, 0, 1).
inline Vec3 reflectLocal(const Vec3& w) { return {-w.x, -w.y, w.z}; }

// Refraction of w (pointing away) through the microfacet normal m, given the Fresnel result
// for cos(w, m). Points away on the other side.
inline Vec3 refractDirection(const Vec3& w, const Vec3& m, const DielectricFresnel& f) {
    return m * (dot(w, m) * f.etaTI + f.cosThetaT) - w * f.etaTI;
}

}  // namespace ears
