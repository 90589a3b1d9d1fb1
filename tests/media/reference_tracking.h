// Reference estimators for the media tests: simpler, independent ways of sampling free
// flights and estimating transmittance, against which the integrator's spectral-MIS walk
// (media/tracking.h) and the media themselves are checked. No renderer code calls these;
// they follow the textbook forms (Woodcock / delta tracking, Novak et al. 2014's ratio
// tracking, pbrt-v4's absorb / scatter / null choice) so that an agreement between them and
// the walk is evidence, not a tautology. (Residual ratio tracking, which the renderer uses
// toward delta lights, is in media/tracking.h and tested against closed forms.)
#pragma once

#include <algorithm>
#include <cmath>

#include "media/medium.h"
#include "media/tracking.h"

namespace ears {

// exp(-sigma * dt) per channel with 0 * inf treated as 0 (a channel with sigma = 0 over an
// infinite segment transmits fully).
inline Rgb segmentTransmittance(const Rgb& sigma, float dt) {
    Rgb r;
    for (int c = 0; c < 3; ++c) r[c] = sigma[c] > 0 ? std::exp(-sigma[c] * dt) : 1.0f;
    return r;
}

// --- (1) homogeneous, closed form -----------------------------------------------------

struct DistanceSample {
    bool collided = false;  // true: an interaction at t; false: passed tMax
    float t = 0;
    // collided: sigma exp(-sigma (t - tMin)); passed: exp(-sigma (tMax - tMin)).
    float pdf = 1;
};

// Samples the first interaction distance in a medium of constant extinction sigmaT.
inline DistanceSample sampleHomogeneousDistance(float sigmaT, float tMin, float tMax, float u) {
    DistanceSample s;
    const float dt = sampleExponential(u, sigmaT);
    if (tMin + dt < tMax) {
        s.collided = true;
        s.t = tMin + dt;
        s.pdf = sigmaT * std::exp(-sigmaT * dt);
    } else {
        s.t = tMax;
        s.pdf = sigmaT > 0 ? std::exp(-sigmaT * (tMax - tMin)) : 1.0f;
    }
    return s;
}

// --- (2) delta tracking ---------------------------------------------------------------

struct FreeFlightSample {
    bool collided = false;  // a real collision at t (else the ray left [tMin, tMax])
    float t = 0;
    Vec3 p;
    MediumSample medium;  // coefficients at p when collided
};

// Delta (Woodcock) tracking in channel `channel`: samples a real collision with density
// sigma_t,c(t) T_c(t), or passes with probability T_c(tMin, tMax). Tentative collisions
// are drawn against the channel's majorant segment by segment and accepted with
// probability sigma_t,c / sigma_maj,c; since sigma_maj bounds sigma_t, the accepted points
// are exactly the first event of an inhomogeneous Poisson process of rate sigma_t,c.
template <class MediumT, class Rng>
FreeFlightSample deltaTrack(const MediumT& medium, const Ray& ray, float tMin, float tMax,
                            int channel, Rng& rng, TrackingWork& work) {
    FreeFlightSample out;
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const float sigmaMaj = seg.sigmaMaj[channel];
        if (!(sigmaMaj > 0)) continue;
        // Distances accumulate in double so that steps below a float ulp of t (dense
        // media far from the origin) still make progress.
        double t = seg.tMin;
        while (true) {
            t += sampleExponential(rng.nextFloat(), sigmaMaj);
            if (!(t < seg.tMax)) break;
            if (!work.spend()) return out;
            const Vec3 p = ray.at(float(t));
            const MediumSample ms = medium.at(p);
            if (rng.nextFloat() * sigmaMaj < ms.sigmaT()[channel]) {
                ++work.realCollisions;
                out.collided = true;
                out.t = float(t);
                out.p = p;
                out.medium = ms;
                return out;
            }
        }
    }
    return out;
}

// --- (3) ratio tracking ----------------------------------------------------------------

// Ratio tracking (Novak et al. 2014): tentative points from a Poisson process of rate
// mu = max_c sigma_maj,c per segment; T *= 1 - sigma_t(x) / mu at each. Unbiased for every
// channel because E[prod (1 - sigma_t/mu)] over a Poisson process of rate mu is
// exp(-int sigma_t), and each factor lies in [0, 1] since mu bounds sigma_t.
template <class MediumT, class Rng>
Rgb ratioTrackingTransmittance(const MediumT& medium, const Ray& ray, float tMin, float tMax,
                               Rng& rng, TrackingWork& work, const TransmittanceRoulette& rr = {}) {
    Rgb T(1.0f);
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const float mu = seg.sigmaMaj.maxValue();
        if (!(mu > 0)) continue;
        const float invMu = 1.0f / mu;
        double t = seg.tMin;
        while (true) {
            t += sampleExponential(rng.nextFloat(), mu);
            if (!(t < seg.tMax)) break;
            if (!work.spend()) return Rgb(0.0f);
            const Rgb sigmaT = medium.at(ray.at(float(t))).sigmaT();
            for (int c = 0; c < 3; ++c) T[c] *= std::max(0.0f, 1.0f - sigmaT[c] * invMu);
            if (!rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
        }
    }
    return T;
}

// Closed form for homogeneous media, residual ratio tracking (media/tracking.h) over the
// majorant grid otherwise.
template <class MediumT, class Rng>
Rgb estimateTransmittance(const MediumT& medium, const Ray& ray, float tMin, float tMax, Rng& rng,
                          TrackingWork& work, const TransmittanceRoulette& rr = {}) {
    if (medium.isHomogeneous()) {
        ++work.segments;
        return segmentTransmittance(medium.at(ray.o).sigmaT(), tMax - tMin);
    }
    return residualRatioTransmittance(medium, ray, tMin, tMax, rng, work, rr);
}

// Chooses absorption, real scattering or a null collision with the hero channel's
// probabilities sigma_a/sigma_maj, sigma_s/sigma_maj and the rest, and updates the path
// weights for Scatter and Null. (Absorb ends the path: nothing to update.) A choice whose
// hero-channel pdf is zero is turned into Absorb, so weights never become NaN.
inline MediumEvent chooseMediumEvent(const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tmaj,
                                     int hero, float u, SpectralMisPath& path) {
    const float maj = sigmaMaj[hero];
    const float pAbsorb = ms.sigmaA[hero] / maj;
    const float pScatter = ms.sigmaS[hero] / maj;
    if (u < pAbsorb) return MediumEvent::Absorb;
    if (u < pAbsorb + pScatter) {
        const float pdf = Tmaj[hero] * ms.sigmaS[hero];
        if (!(pdf > 0)) return MediumEvent::Absorb;
        path.beta *= Tmaj * ms.sigmaS / pdf;
        path.rU *= Tmaj * ms.sigmaS / pdf;
        return MediumEvent::Scatter;
    }
    return applyNullCollision(ms.sigmaT(), sigmaMaj, Tmaj, hero, path);
}

}  // namespace ears
