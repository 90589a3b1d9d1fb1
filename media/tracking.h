// Free-flight sampling and transmittance estimation in media (all unbiased).
//
// Every routine takes the medium, a world ray with a unit direction and the segment
// [tMin, tMax] of it that lies in the medium, a random source and a TrackingWork counter.
// The random source is any object with `float nextFloat()` returning uniform [0, 1)
// (ears::Pcg32, or an adapter around the integrator's sampler).
//
// Work bound: every tentative collision (a density lookup) counts against
// TrackingWork::limit. When the limit is reached the routine stops, sets
// `limitHit`, and returns a zero estimate (a bounded, reported bias instead of a hang).
// The counter is meant to live for a whole path so that one limit bounds the path.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/rgb.h"
#include "core/vec.h"
#include "media/medium.h"

namespace ears {

struct TrackingWork {
    uint64_t limit = 1000000;     // max tentative collisions (null + real) per path
    uint64_t collisions = 0;      // tentative collisions: density lookups
    uint64_t realCollisions = 0;  // absorption/scattering events (callers add theirs)
    uint64_t segments = 0;        // majorant segments visited
    bool limitHit = false;

    uint64_t nullCollisions() const {
        return collisions > realCollisions ? collisions - realCollisions : 0;
    }
    // Counts one tentative collision; false (and limitHit) when the budget is spent.
    bool spend() {
        if (collisions >= limit) {
            limitHit = true;
            return false;
        }
        ++collisions;
        return true;
    }
};

// Roulette of small transmittance estimates: once the largest channel of the running
// estimate T falls below `threshold`, the walk continues with probability
// max(T) / threshold and T is divided by it (so E[T] is unchanged and a surviving
// estimate never drops below the threshold again without a further collision).
struct TransmittanceRoulette {
    float threshold = 0.1f;  // 0 disables roulette
};

// exp(-sigma * dt) per channel with 0 * inf treated as 0 (a channel with sigma = 0 over an
// infinite segment transmits fully).
inline Rgb segmentTransmittance(const Rgb& sigma, float dt) {
    Rgb r;
    for (int c = 0; c < 3; ++c) r[c] = sigma[c] > 0 ? std::exp(-sigma[c] * dt) : 1.0f;
    return r;
}

// A distance with density sigma exp(-sigma t), from u in [0, 1). Infinite for sigma = 0.
inline float sampleExponential(float u, float sigma) {
    return sigma > 0 ? -std::log1p(-u) / sigma : kInfinity;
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
template <class Rng>
FreeFlightSample deltaTrack(const Medium& medium, const Ray& ray, float tMin, float tMax,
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

// --- (3) ratio tracking and residual ratio tracking -----------------------------------

namespace detail {
template <class Rng>
bool rouletteTransmittance(Rgb& T, const TransmittanceRoulette& rr, Rng& rng) {
    const float m = T.maxValue();
    if (!(m > 0)) return false;
    if (m < rr.threshold) {
        const float q = m / rr.threshold;
        if (rng.nextFloat() >= q) {
            T = Rgb(0.0f);
            return false;
        }
        T /= q;
    }
    return true;
}
}  // namespace detail

// Ratio tracking (Novak et al. 2014): tentative points from a Poisson process of rate
// mu = max_c sigma_maj,c per segment; T *= 1 - sigma_t(x) / mu at each. Unbiased for every
// channel because E[prod (1 - sigma_t/mu)] over a Poisson process of rate mu is
// exp(-int sigma_t), and each factor lies in [0, 1] since mu bounds sigma_t.
template <class Rng>
Rgb ratioTrackingTransmittance(const Medium& medium, const Ray& ray, float tMin, float tMax,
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
            if (!detail::rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
        }
    }
    return T;
}

// Residual ratio tracking (Novak et al. 2014) with the per-segment minimum as control:
// sigma_t = sigma_c + sigma_r with sigma_c = sigmaMin constant on the segment, so
// T = exp(-sigma_c dt) * E[prod (1 - sigma_r(x) / mu_r)] with mu_r = max_c (sigmaMaj -
// sigmaMin). Homogeneous segments (sigmaMin == sigmaMaj) cost no lookup and have zero
// variance.
template <class Rng>
Rgb residualRatioTrackingTransmittance(const Medium& medium, const Ray& ray, float tMin, float tMax,
                                       Rng& rng, TrackingWork& work,
                                       const TransmittanceRoulette& rr = {}) {
    Rgb T(1.0f);
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const Rgb control = seg.sigmaMin;
        T *= segmentTransmittance(control, seg.tMax - seg.tMin);
        Rgb residualMaj = seg.sigmaMaj - control;
        const float mu = residualMaj.maxValue();
        if (!(mu > 0)) {
            if (!detail::rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
            continue;
        }
        const float invMu = 1.0f / mu;
        double t = seg.tMin;
        while (true) {
            t += sampleExponential(rng.nextFloat(), mu);
            if (!(t < seg.tMax)) break;
            if (!work.spend()) return Rgb(0.0f);
            const Rgb residual = medium.at(ray.at(float(t))).sigmaT() - control;
            for (int c = 0; c < 3; ++c) T[c] *= std::max(0.0f, 1.0f - residual[c] * invMu);
            if (!detail::rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
        }
        if (!detail::rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
    }
    return T;
}

// The transmittance estimator an integrator should call: closed form for homogeneous
// media, residual ratio tracking over the majorant grid otherwise.
template <class Rng>
Rgb estimateTransmittance(const Medium& medium, const Ray& ray, float tMin, float tMax, Rng& rng,
                          TrackingWork& work, const TransmittanceRoulette& rr = {}) {
    if (medium.isHomogeneous()) {
        ++work.segments;
        return segmentTransmittance(medium.at(ray.o).sigmaT(), tMax - tMin);
    }
    return residualRatioTrackingTransmittance(medium, ray, tMin, tMax, rng, work, rr);
}

// --- (4) spectral MIS null-scattering walk (Miller et al. 2019, pbrt-v4 SampleT_maj) ---

// Walks the majorant segments of [tMin, tMax], sampling tentative collisions with the
// majorant of the `hero` channel. At each one it calls
//     bool callback(const Vec3& p, const MediumSample& ms, const Rgb& sigmaMaj,
//                   const Rgb& Tmaj)
// where Tmaj is the RGB majorant transmittance since the previous event (the hero
// channel's sampling density of this collision is Tmaj[hero] * sigmaMaj[hero]). The
// callback decides absorb / real scatter / null and updates the caller's throughput and
// rescaled path probabilities; it returns false to stop the walk. Returns the majorant
// transmittance from the last event to tMax (the walk escaped; its hero-channel
// probability is the returned value's [hero] channel), or Rgb(1) when the callback
// stopped the walk, or Rgb(0) with work.limitHit when the work bound was reached.
template <class Rng, class Callback>
Rgb sampleMajorantWalk(const Medium& medium, const Ray& ray, float tMin, float tMax, int hero,
                       Rng& rng, TrackingWork& work, Callback&& callback) {
    Rgb Tmaj(1.0f);
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const float sigmaHero = seg.sigmaMaj[hero];
        if (!(sigmaHero > 0)) {
            // No collisions for the hero channel; the others still attenuate.
            Tmaj *= segmentTransmittance(seg.sigmaMaj, seg.tMax - seg.tMin);
            continue;
        }
        double t = seg.tMin;
        while (true) {
            const double tNext = t + sampleExponential(rng.nextFloat(), sigmaHero);
            if (!(tNext < seg.tMax)) {
                Tmaj *= segmentTransmittance(seg.sigmaMaj, float(seg.tMax - t));
                break;
            }
            Tmaj *= segmentTransmittance(seg.sigmaMaj, float(tNext - t));
            t = tNext;
            if (!work.spend()) return Rgb(0.0f);
            const Vec3 p = ray.at(float(t));
            if (!callback(p, medium.at(p), seg.sigmaMaj, Tmaj)) return Rgb(1.0f);
            Tmaj = Rgb(1.0f);
        }
    }
    return Tmaj;
}

// Multiplicative factors of a shadow-ray transmittance estimate under spectral MIS:
// Tray is the ratio-tracking weight per channel divided by the hero channel's sampling
// probability; rU / rL are the rescaled probabilities (channel pdf / hero pdf) of sampling
// the same null-collision sequence by delta tracking (unidirectional) and by ratio
// tracking (light path). The unbiased per-channel transmittance alone is
// Tray / average(rL) (one-sample MIS over the hero channel chosen uniformly); an integrator
// multiplies all three into its running beta, r_u, r_l and divides by average(r_u + r_l)
// at the light, exactly as pbrt-v4's volpath.
struct SpectralTransmittance {
    Rgb Tray{1.0f}, rU{1.0f}, rL{1.0f};
};

template <class Rng>
SpectralTransmittance spectralMisTransmittance(const Medium& medium, const Ray& ray, float tMin,
                                               float tMax, int hero, Rng& rng, TrackingWork& work,
                                               const TransmittanceRoulette& rr = {}) {
    SpectralTransmittance st;
    const Rgb Tmaj = sampleMajorantWalk(
        medium, ray, tMin, tMax, hero, rng, work,
        [&](const Vec3&, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tm) {
            Rgb sigmaN = sigmaMaj - ms.sigmaT();
            for (int c = 0; c < 3; ++c) sigmaN[c] = std::max(sigmaN[c], 0.0f);
            const float pdf = Tm[hero] * sigmaMaj[hero];
            st.Tray *= Tm * sigmaN / pdf;
            st.rL *= Tm * sigmaMaj / pdf;
            st.rU *= Tm * sigmaN / pdf;
            // Roulette on the MIS-weighted estimate; only Tray is rescaled because the
            // estimate is linear in it while rU, rL are probabilities.
            const Rgb est = st.Tray / std::max(1e-30f, (st.rL + st.rU).average());
            if (est.maxValue() < rr.threshold) {
                const float q = est.maxValue() / rr.threshold;
                if (!(q > 0) || rng.nextFloat() >= q) {
                    st.Tray = Rgb(0.0f);
                    return false;
                }
                st.Tray /= q;
            }
            return !st.Tray.isBlack();
        });
    if (work.limitHit || st.Tray.isBlack()) {
        st.Tray = Rgb(0.0f);
        return st;
    }
    // Escaped: the hero channel passed the remaining distance with probability Tmaj[hero].
    if (!(Tmaj[hero] > 0)) {
        st.Tray = Rgb(0.0f);
        return st;
    }
    st.Tray *= Tmaj / Tmaj[hero];
    st.rL *= Tmaj / Tmaj[hero];
    st.rU *= Tmaj / Tmaj[hero];
    return st;
}

// --- spectral MIS bookkeeping for the unidirectional walk (pbrt-v4 volpath) -----------
//
// A path carries beta (throughput divided by the hero channel's path pdf) and the
// rescaled probabilities rU (unidirectional, per channel: that channel's path pdf divided
// by the hero's) and rL (the same for light sampling, used to MIS emitter hits against
// NEE). An estimate for channel c is beta_c * f / average(rU) (or average(rU + rL) when
// light sampling also produced the path): one-sample MIS over the channel that drove the
// sampling, unbiased when the hero channel is chosen uniformly per path.

struct SpectralMisPath {
    Rgb beta{1.0f}, rU{1.0f}, rL{1.0f};
};

enum class MediumEvent { Absorb, Scatter, Null };

// Emission picked up at a tentative collision: pbrt-v4 scores it at every one (absorb,
// scatter or null alike), an unbiased estimate of the integral of T sigma_a Le along the
// walk. Volume emission is not light-sampled, so no NEE weight applies. Returns the
// radiance contribution to add to the path's estimate (call before chooseMediumEvent).
inline Rgb emissionAtCollision(const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tmaj,
                               int hero, const SpectralMisPath& path) {
    const float pdf = sigmaMaj[hero] * Tmaj[hero];
    if (!(pdf > 0)) return Rgb(0.0f);
    const Rgb betap = path.beta * Tmaj / pdf;
    const Rgb rE = path.rU * sigmaMaj * Tmaj / pdf;
    const float avg = rE.average();
    if (!(avg > 0)) return Rgb(0.0f);
    return betap * ms.sigmaA * ms.Le / avg;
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
    Rgb sigmaN = sigmaMaj - ms.sigmaT();
    for (int c = 0; c < 3; ++c) sigmaN[c] = std::max(sigmaN[c], 0.0f);
    const float pdf = Tmaj[hero] * sigmaN[hero];
    if (!(pdf > 0)) return MediumEvent::Absorb;
    path.beta *= Tmaj * sigmaN / pdf;
    path.rU *= Tmaj * sigmaN / pdf;
    path.rL *= Tmaj * sigmaMaj / pdf;
    return MediumEvent::Null;
}

// Mitsuba 3's volpath choice: a real collision (hero probability sigma_t / sigma_maj)
// always scatters and carries the single-scattering albedo in its weight, instead of ending
// the path with probability sigma_a / sigma_maj. Same expectation as chooseMediumEvent; far
// less variance for low or chromatic albedos (roulette decides later whether to go on).
// Returns Absorb only when the weight is zero (no scattering at all) or a pdf vanishes.
inline MediumEvent chooseCollisionAlbedoWeighted(const MediumSample& ms, const Rgb& sigmaMaj,
                                                 const Rgb& Tmaj, int hero, float u,
                                                 SpectralMisPath& path) {
    const Rgb sigmaT = ms.sigmaT();
    if (u < sigmaT[hero] / sigmaMaj[hero]) {
        const float pdf = Tmaj[hero] * sigmaT[hero];
        if (!(pdf > 0)) return MediumEvent::Absorb;
        path.beta *= Tmaj * ms.sigmaS / pdf;
        path.rU *= Tmaj * sigmaT / pdf;
        return path.beta.isBlack() ? MediumEvent::Absorb : MediumEvent::Scatter;
    }
    Rgb sigmaN = sigmaMaj - sigmaT;
    for (int c = 0; c < 3; ++c) sigmaN[c] = std::max(sigmaN[c], 0.0f);
    const float pdf = Tmaj[hero] * sigmaN[hero];
    if (!(pdf > 0)) return MediumEvent::Absorb;
    path.beta *= Tmaj * sigmaN / pdf;
    path.rU *= Tmaj * sigmaN / pdf;
    path.rL *= Tmaj * sigmaMaj / pdf;
    return MediumEvent::Null;
}

// After sampleMajorantWalk returned `Tmaj` because the walk passed tMax: divides by the
// hero channel's probability of that. Returns false (path has zero weight) if it is 0.
inline bool applyEscape(const Rgb& Tmaj, int hero, SpectralMisPath& path) {
    const float p = Tmaj[hero];
    if (!(p > 0)) {
        path.beta = Rgb(0.0f);
        return false;
    }
    path.beta *= Tmaj / p;
    path.rU *= Tmaj / p;
    path.rL *= Tmaj / p;
    return true;
}

}  // namespace ears
