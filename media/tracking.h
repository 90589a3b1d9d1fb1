// Free-flight sampling and transmittance estimation in media, as the volumetric
// integrator uses them (all unbiased): the spectral-MIS null-scattering walk and its
// bookkeeping. Simpler estimators that serve as independent references for these (closed-form
// distances, delta, ratio and residual ratio tracking) live with the tests
// (tests/media/reference_tracking.h).
//
// Every routine takes the medium, a world ray with a unit direction and the segment
// [tMin, tMax] of it that lies in the medium, a random source and a TrackingWork counter.
// The medium is a template parameter: called with a concrete final class (through
// visitMedium, media/medium_dispatch.h) the density lookup of every tentative collision is
// a direct, inlinable call; called with `const Medium&` it is a virtual one.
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

// tau += sigma * dt per channel, with 0 * inf treated as 0 (a channel with sigma = 0 over
// an infinite segment transmits fully).
inline void addOpticalDepth(Rgb& tau, const Rgb& sigma, float dt) {
    for (int c = 0; c < 3; ++c)
        if (sigma[c] > 0) tau[c] += sigma[c] * dt;
}

// exp(-tau) per channel; one exponential when tau is grey.
inline Rgb opticalDepthTransmittance(const Rgb& tau) {
    if (tau.r == tau.g && tau.r == tau.b) return Rgb(std::exp(-tau.r));
    return Rgb(std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b));
}

// A distance with density sigma exp(-sigma t), from u in [0, 1). Infinite for sigma = 0.
// log(1 - u) rather than log1p(-u): logf is several times faster than log1pf, and the
// difference (the rounding of 1 - u for tiny u) moves a distance by under a float ulp of
// itself. 1 - u >= 2^-24 for every u the samplers return, so the log is finite.
inline float sampleExponential(float u, float sigma) {
    return sigma > 0 ? -std::log(1.0f - u) / sigma : kInfinity;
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
template <class MediumT, class Rng, class Callback>
Rgb sampleMajorantWalk(const MediumT& medium, const Ray& ray, float tMin, float tMax, int hero,
                       Rng& rng, TrackingWork& work, Callback&& callback) {
    // The hero channel's majorant optical depth to the next tentative collision is drawn
    // once (an Exp(1) variable) and spent over the segments it spans. By the exponential's
    // memorylessness this is the same Poisson process as drawing afresh in each segment (as
    // pbrt-v4 does), but a segment the walk passes through costs a few multiply-adds instead
    // of a log and an exp, and most segments of a fine majorant grid are passed through.
    // tau: every channel's majorant optical depth since the previous event.
    Rgb tau(0.0f);
    double depthLeft = 0;  // hero optical depth still to go, once drawn
    bool drawn = false;
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const float sigmaHero = seg.sigmaMaj[hero];
        // Distances accumulate in double so that steps below a float ulp of t (dense
        // media far from the origin) still make progress.
        double t = seg.tMin;
        while (sigmaHero > 0) {
            if (!drawn) {
                depthLeft = sampleExponential(rng.nextFloat(), 1.0f);
                drawn = true;
            }
            // Compared as optical depths, so that a segment passed through (most of them)
            // costs a multiplication, and the division only comes with a collision.
            const double segmentDepth = double(sigmaHero) * (double(seg.tMax) - t);
            if (!(depthLeft < segmentDepth)) {  // no collision in the rest of this segment
                depthLeft = std::max(0.0, depthLeft - segmentDepth);
                break;
            }
            // Rounding may put the collision an ulp past the segment: it stays at its end.
            const double dt = std::min(depthLeft / sigmaHero, double(seg.tMax) - t);
            addOpticalDepth(tau, seg.sigmaMaj, float(dt));
            t += dt;
            drawn = false;
            if (!work.spend()) return Rgb(0.0f);
            const Vec3 p = ray.at(float(t));
            if (!callback(p, medium.at(p), seg.sigmaMaj, opticalDepthTransmittance(tau)))
                return Rgb(1.0f);
            tau = Rgb(0.0f);
        }
        addOpticalDepth(tau, seg.sigmaMaj, float(seg.tMax - t));
    }
    return opticalDepthTransmittance(tau);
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

// The shadow walk below, averaged over its outcomes in a homogeneous medium. There
// sigma_maj = sigma_t, so sigma_n = 0: the first tentative collision ends the walk (Tray 0)
// and it passes with probability Tmaj[hero], with Tray = rU = rL = Tmaj / Tmaj[hero]. An
// estimate is linear in Tray with rU, rL fixed, so passing for sure with Tray = Tmaj (the
// closed form) and the same rU, rL has the walk's expectation exactly: the MIS weights
// against phase and BSDF sampling are unchanged, and the binary noise of the walk (variance
// T (1 - T) for grey fog) is gone.
inline SpectralTransmittance homogeneousSpectralTransmittance(const Rgb& sigmaT, float length,
                                                              int hero, TrackingWork& work) {
    ++work.segments;
    Rgb tau(0.0f);
    addOpticalDepth(tau, sigmaT, length);
    const Rgb T = opticalDepthTransmittance(tau);
    SpectralTransmittance st;
    if (!(T[hero] > 0)) {  // the walk never passes: its expectation is 0
        st.Tray = Rgb(0.0f);
        return st;
    }
    st.Tray = T;
    st.rU = T / T[hero];
    st.rL = st.rU;
    return st;
}

template <class MediumT, class Rng>
SpectralTransmittance spectralMisTransmittance(const MediumT& medium, const Ray& ray, float tMin,
                                               float tMax, int hero, Rng& rng, TrackingWork& work,
                                               const TransmittanceRoulette& rr = {}) {
    if (medium.isHomogeneous())
        return homogeneousSpectralTransmittance(medium.at(ray.o).sigmaT(), tMax - tMin, hero, work);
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

// --- residual ratio tracking, where no MIS weight reads the shadow walk --------------

// Roulette of a running transmittance estimate T (see TransmittanceRoulette). False when T
// is zero or was rouletted away (T is then 0).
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

// Residual ratio tracking (Novak et al. 2014), every channel at once: on each majorant
// segment sigma_t = sigma_c + sigma_r with the control sigma_c = sigmaMin, so
// T = exp(-sigma_c dt) * E[prod (1 - sigma_r(x) / mu)] over a Poisson process of rate
// mu = max_c (sigmaMaj - sigmaMin); every factor lies in [0, 1] since mu bounds sigma_r.
// Where a cell's minimum is a good part of its maximum this takes fewer lookups than ratio
// tracking's rate sigmaMaj, and homogeneous media and segments need none (zero variance). Unlike
// the spectral-MIS walk it yields no path probabilities, so it serves only estimates that no MIS
// weight combines with a walk's null collisions: shadow rays toward delta lights, or with light
// sampling alone. As in sampleMajorantWalk, one Exp(1) optical depth is spent across the segments
// it spans.
template <class MediumT, class Rng>
Rgb residualRatioTransmittance(const MediumT& medium, const Ray& ray, float tMin, float tMax,
                               Rng& rng, TrackingWork& work, const TransmittanceRoulette& rr = {}) {
    Rgb T(1.0f);
    double depthLeft = 0;  // optical depth at rate mu still to go, once drawn
    bool drawn = false;
    MajorantIterator it = medium.majorants(ray, tMin, tMax);
    MajorantSegment seg;
    while (it.next(seg)) {
        ++work.segments;
        const Rgb control = seg.sigmaMin;
        if (!control.isBlack()) {
            Rgb tau(0.0f);
            addOpticalDepth(tau, control, seg.tMax - seg.tMin);
            T *= opticalDepthTransmittance(tau);
        }
        const float mu = (seg.sigmaMaj - control).maxValue();
        if (mu > 0) {
            const float invMu = 1.0f / mu;
            double t = seg.tMin;
            while (true) {
                if (!drawn) {
                    depthLeft = sampleExponential(rng.nextFloat(), 1.0f);
                    drawn = true;
                }
                const double segmentDepth = double(mu) * (double(seg.tMax) - t);
                if (!(depthLeft < segmentDepth)) {
                    depthLeft = std::max(0.0, depthLeft - segmentDepth);
                    break;
                }
                t = std::min(t + depthLeft / mu, double(seg.tMax));
                drawn = false;
                if (!work.spend()) return Rgb(0.0f);
                const Rgb residual = medium.at(ray.at(float(t))).sigmaT() - control;
                for (int c = 0; c < 3; ++c) T[c] *= std::max(0.0f, 1.0f - residual[c] * invMu);
                if (!rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
            }
        }
        if (!rouletteTransmittance(T, rr, rng)) return Rgb(0.0f);
    }
    return T;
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
// radiance contribution to add to the path's estimate (call before choosing the event).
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

// The weights of a null collision (hero probability sigma_n / sigma_maj, sigma_n =
// sigma_maj - sigma_t): beta and rU by Tmaj sigma_n / pdf, rL by Tmaj sigma_maj / pdf, where
// pdf is the hero channel's Tmaj sigma_n. Absorb (zero weight) when that pdf vanishes.
inline MediumEvent applyNullCollision(const Rgb& sigmaT, const Rgb& sigmaMaj, const Rgb& Tmaj,
                                      int hero, SpectralMisPath& path) {
    Rgb sigmaN = sigmaMaj - sigmaT;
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
// the path with probability sigma_a / sigma_maj (pbrt-v4's absorb / scatter / null choice,
// chooseMediumEvent in tests/media/reference_tracking.h). Same expectation; far less variance for
// low or chromatic albedos (roulette decides later whether to go on). Returns Absorb only when the
// weight is zero (no scattering at all) or a pdf vanishes.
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
    return applyNullCollision(sigmaT, sigmaMaj, Tmaj, hero, path);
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
