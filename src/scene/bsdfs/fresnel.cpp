#include "scene/bsdfs/fresnel.h"

#include <cmath>

namespace ears {

DielectricFresnel fresnelDielectric(float cosThetaI, float eta) {
    DielectricFresnel r;
    const bool outside = cosThetaI >= 0;
    r.etaIT = outside ? eta : 1.0f / eta;
    r.etaTI = outside ? 1.0f / eta : eta;
    const float cosThetaTSqr = 1.0f - r.etaTI * r.etaTI * (1.0f - cosThetaI * cosThetaI);
    if (cosThetaTSqr <= 0) {
        // Total internal reflection: no transmitted direction exists.
        r.reflectance = 1.0f;
        r.cosThetaT = 0.0f;
        return r;
    }
    const float cosI = std::fabs(cosThetaI);
    const float cosT = std::sqrt(cosThetaTSqr);
    r.cosThetaT = outside ? -cosT : cosT;
    if (eta == 1.0f) {
        r.reflectance = 0.0f;  // index-matched: nothing reflects
        return r;
    }
    if (cosI == 0.0f) {
        r.reflectance = 1.0f;  // exactly grazing
        return r;
    }
    const float s = (r.etaIT * cosT - cosI) / (r.etaIT * cosT + cosI);
    const float p = (r.etaIT * cosI - cosT) / (r.etaIT * cosI + cosT);
    r.reflectance = 0.5f * (s * s + p * p);
    return r;
}

namespace {

float conductorChannel(float cosI, float eta, float k) {
    // Closed-form unpolarized Fresnel reflectance for a complex IOR (e.g. pbrt-v3, Sec. 8.2;
    // Born & Wolf): a^2 + b^2 and a are the squared modulus and real part of the
    // complex cosine of the transmitted wave.
    const float cos2 = cosI * cosI;
    const float sin2 = 1.0f - cos2;
    const float t0 = eta * eta - k * k - sin2;
    const float a2PlusB2 = safeSqrt(t0 * t0 + 4.0f * eta * eta * k * k);
    const float a = safeSqrt(0.5f * (a2PlusB2 + t0));
    const float t1 = a2PlusB2 + cos2;
    const float t2 = 2.0f * cosI * a;
    const float rs = (t1 - t2) / (t1 + t2);
    const float t3 = a2PlusB2 * cos2 + sin2 * sin2;
    const float t4 = t2 * sin2;
    const float rp = rs * (t3 - t4) / (t3 + t4);
    const float r = 0.5f * (rs + rp);
    return std::isfinite(r) ? clampValue(r, 0.0f, 1.0f) : 1.0f;
}

}  // namespace

Rgb fresnelConductor(float cosThetaI, const Rgb& eta, const Rgb& k) {
    const float c = std::fmin(std::fabs(cosThetaI), 1.0f);
    return {conductorChannel(c, eta.r, k.r), conductorChannel(c, eta.g, k.g),
            conductorChannel(c, eta.b, k.b)};
}

float fresnelDiffuseReflectance(float eta) {
    const float invEta = 1.0f / eta;
    if (eta < 1.0f) {
        // Egan & Hilgeman (1973) fit, accurate for the eta < 1 side.
        return 0.0636f * invEta + (eta * (eta * -1.4399f + 0.7099f) + 0.6681f);
    }
    // d'Eon & Irving (2011) quintic in 1/eta, accurate up to eta = 10.
    const float c[6] = {0.919317f, -3.4793f, 6.75335f, -7.80989f, 4.98554f, -1.36881f};
    float v = c[5];
    for (int i = 4; i >= 0; --i) v = v * invEta + c[i];
    return v;
}

}  // namespace ears
