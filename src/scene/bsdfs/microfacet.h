// Beckmann and GGX (Trowbridge-Reitz) microfacet distributions, anisotropic, with Smith
// shadowing-masking and sampling of microfacet normals, in the local shading frame.
//
// Sampling: GGX uses the distribution of visible normals (Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals") when sampleVisible is set; Beckmann always samples
// D(m) cos(theta_m) (Walter et al. 2007). Both are exact, only their variance differs.
#pragma once

#include <string>

#include "core/vec.h"

namespace ears {

enum class MicrofacetType { Beckmann, GGX };

class MicrofacetDistribution {
public:
    // Alphas are clamped to 1e-4 (as in Mitsuba): smaller values overflow D.
    MicrofacetDistribution(MicrofacetType type, float alphaU, float alphaV,
                           bool sampleVisible = true);

    MicrofacetType type() const { return type_; }
    float alphaU() const { return alphaU_; }
    float alphaV() const { return alphaV_; }
    bool isIsotropic() const { return alphaU_ == alphaV_; }
    // True when sample() draws visible normals for the given direction.
    bool samplesVisibleNormals() const { return visible_; }

    // Normal distribution D(m) (per unit solid angle of m, projected area normalised).
    float D(const Vec3& m) const;
    // Smith's masking for direction v and microfacet normal m; zero when v sees the back
    // of the microfacet.
    float G1(const Vec3& v, const Vec3& m) const;
    // Separable shadowing-masking G1(wo) G1(wi).
    float G(const Vec3& wo, const Vec3& wi, const Vec3& m) const { return G1(wo, m) * G1(wi, m); }

    // Samples a microfacet normal (upper hemisphere) seen from w, which must have w.z > 0.
    Vec3 sample(const Vec3& w, Vec2 u) const;
    // Density of sample() producing m, per unit solid angle of m.
    float pdf(const Vec3& w, const Vec3& m) const;

private:
    MicrofacetType type_;
    float alphaU_, alphaV_;
    bool visible_;
};

// Parses "beckmann" / "ggx" (case-insensitive); returns false for anything else.
bool parseMicrofacetType(const std::string& name, MicrofacetType* type);

// Directional albedo of a smooth-Fresnel microfacet interface seen from w (w.z > 0): the
// fraction of light reflected (reflectance) or refracted (transmittance) once, including
// masking of the outgoing direction. Computed by deterministic quadrature over the visible
// normals, like Mitsuba's eval_reflectance / eval_transmittance. `eta` = n_below / n_above.
float microfacetReflectance(const MicrofacetDistribution& distr, const Vec3& w, float eta);
float microfacetTransmittance(const MicrofacetDistribution& distr, const Vec3& w, float eta);

}  // namespace ears
