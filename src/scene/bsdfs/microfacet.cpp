#include "scene/bsdfs/microfacet.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/math.h"
#include "core/warp.h"
#include "scene/bsdfs/fresnel.h"

namespace ears {

MicrofacetDistribution::MicrofacetDistribution(MicrofacetType type, float alphaU, float alphaV,
                                               bool sampleVisible)
    : type_(type),
      alphaU_(std::max(alphaU, 1e-4f)),
      alphaV_(std::max(alphaV, 1e-4f)),
      visible_(sampleVisible && type == MicrofacetType::GGX) {}

float MicrofacetDistribution::D(const Vec3& m) const {
    const float cosTheta = m.z;
    if (cosTheta <= 0) return 0.0f;
    const float cos2 = cosTheta * cosTheta;
    const float sx = m.x / alphaU_, sy = m.y / alphaV_;
    float result;
    if (type_ == MicrofacetType::Beckmann) {
        result = std::exp(-(sx * sx + sy * sy) / cos2) / (kPi * alphaU_ * alphaV_ * cos2 * cos2);
    } else {
        const float t = sx * sx + sy * sy + cos2;
        result = 1.0f / (kPi * alphaU_ * alphaV_ * t * t);
    }
    // Tiny values only produce denormal noise (and 0 * inf later): flush them.
    return (result * cosTheta > 1e-20f && std::isfinite(result)) ? result : 0.0f;
}

float MicrofacetDistribution::G1(const Vec3& v, const Vec3& m) const {
    // A facet is visible only from its own side of both the facet and the macro surface.
    if (dot(v, m) * v.z <= 0) return 0.0f;
    const float xy2 = sqr(alphaU_ * v.x) + sqr(alphaV_ * v.y);
    if (xy2 == 0) return 1.0f;
    const float tanThetaAlpha2 = xy2 / (v.z * v.z);
    if (type_ == MicrofacetType::Beckmann) {
        // Walter et al. 2007's rational fit of the Beckmann Smith term (< 0.35% error),
        // the same one Mitsuba uses.
        const float a = 1.0f / std::sqrt(tanThetaAlpha2);
        if (a >= 1.6f) return 1.0f;
        return (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
    }
    return 2.0f / (1.0f + std::sqrt(1.0f + tanThetaAlpha2));
}

Vec3 MicrofacetDistribution::sample(const Vec3& w, Vec2 u) const {
    if (visible_) {
        // Heitz 2018: stretch w to the alpha = 1 configuration, sample the projected
        // hemisphere's visible half-disk, unstretch.
        const Vec3 vh = normalize(Vec3(alphaU_ * w.x, alphaV_ * w.y, w.z));
        const float lenSq = vh.x * vh.x + vh.y * vh.y;
        const Vec3 t1 =
            lenSq > 0 ? Vec3(-vh.y, vh.x, 0) * (1.0f / std::sqrt(lenSq)) : Vec3(1, 0, 0);
        const Vec3 t2 = cross(vh, t1);
        const float r = std::sqrt(u.x);
        const float phi = kTwoPi * u.y;
        const float p1 = r * std::cos(phi);
        float p2 = r * std::sin(phi);
        const float s = 0.5f * (1.0f + vh.z);
        p2 = (1.0f - s) * safeSqrt(1.0f - p1 * p1) + s * p2;
        const Vec3 nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1.0f - p1 * p1 - p2 * p2);
        return normalize(Vec3(alphaU_ * nh.x, alphaV_ * nh.y, std::max(1e-7f, nh.z)));
    }
    // Sample D(m) cos(theta_m): azimuth first (anisotropic stretch), then elevation.
    float cosPhi, sinPhi, alpha2;
    if (isIsotropic()) {
        const float phi = kTwoPi * u.y;
        cosPhi = std::cos(phi);
        sinPhi = std::sin(phi);
        alpha2 = alphaU_ * alphaU_;
    } else {
        float phi = std::atan(alphaV_ / alphaU_ * std::tan(kTwoPi * u.y + 0.5f * kPi));
        if (u.y > 0.5f) phi += kPi;
        cosPhi = std::cos(phi);
        sinPhi = std::sin(phi);
        alpha2 = 1.0f / (sqr(cosPhi / alphaU_) + sqr(sinPhi / alphaV_));
    }
    float tan2;
    if (type_ == MicrofacetType::Beckmann) {
        tan2 = -alpha2 * std::log1p(-std::min(u.x, kOneMinusEpsilon));
    } else {
        tan2 = alpha2 * u.x / std::max(1.0f - u.x, 1e-7f);
    }
    const float cosTheta = 1.0f / std::sqrt(1.0f + tan2);
    const float sinTheta = safeSqrt(1.0f - cosTheta * cosTheta);
    return {cosPhi * sinTheta, sinPhi * sinTheta, cosTheta};
}

float MicrofacetDistribution::pdf(const Vec3& w, const Vec3& m) const {
    if (visible_) {
        if (w.z <= 0) return 0.0f;
        return D(m) * G1(w, m) * std::max(0.0f, dot(w, m)) / w.z;
    }
    return D(m) * std::max(0.0f, m.z);
}

bool parseMicrofacetType(const std::string& name, MicrofacetType* type) {
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == "beckmann") {
        *type = MicrofacetType::Beckmann;
        return true;
    }
    if (lower == "ggx") {
        *type = MicrofacetType::GGX;
        return true;
    }
    return false;
}

namespace {

// E over visible normals m (for direction w) of g(m), by a midpoint rule on the sampler's
// unit square. Without a visible-normal sampler the D cos sampler is reweighted to the
// visible-normal density G1(w, m) max(0, w.m) / (w.z m.z).
template <typename Integrand>
double visibleNormalExpectation(const MicrofacetDistribution& distr, const Vec3& w, Integrand g) {
    constexpr int kRes = 64;
    // The visible-normal sampler is used whatever the distribution's own setting.
    const MicrofacetDistribution sampler(distr.type(), distr.alphaU(), distr.alphaV(), true);
    double sum = 0;
    for (int i = 0; i < kRes; ++i) {
        for (int j = 0; j < kRes; ++j) {
            const Vec2 u((float(i) + 0.5f) / float(kRes), (float(j) + 0.5f) / float(kRes));
            const Vec3 m = sampler.sample(w, u);
            double weight = 1.0;
            if (!sampler.samplesVisibleNormals()) {
                weight = distr.G1(w, m) * std::max(0.0f, dot(w, m)) / (w.z * m.z);
            }
            if (weight > 0) sum += weight * g(m);
        }
    }
    return sum / (kRes * kRes);
}

}  // namespace

float microfacetReflectance(const MicrofacetDistribution& distr, const Vec3& w, float eta) {
    if (w.z <= 0) return 0.0f;
    return static_cast<float>(visibleNormalExpectation(distr, w, [&](const Vec3& m) -> double {
        const Vec3 wr = reflect(w, m);
        if (wr.z <= 0) return 0.0;
        return fresnelDielectric(dot(w, m), eta).reflectance * distr.G1(wr, m);
    }));
}

float microfacetTransmittance(const MicrofacetDistribution& distr, const Vec3& w, float eta) {
    if (w.z <= 0) return 0.0f;
    return static_cast<float>(visibleNormalExpectation(distr, w, [&](const Vec3& m) -> double {
        const DielectricFresnel f = fresnelDielectric(dot(w, m), eta);
        if (f.reflectance >= 1.0f) return 0.0;
        const Vec3 wt = refractDirection(w, m, f);
        if (wt.z * w.z >= 0) return 0.0;
        return (1.0f - f.reflectance) * distr.G1(wt, m);
    }));
}

}  // namespace ears
