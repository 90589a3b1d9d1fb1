// Spectral MIS (hero channel with rescaled path probabilities): per-channel unbiasedness of
// transmittance, collision and emission estimates in strongly chromatic media.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "media/homogeneous_medium.h"
#include "media/reference_tracking.h"
#include "media_test_util.h"

namespace ears {
namespace {

using test::expectUnbiased;

struct WalkScores {
    Rgb escaped, scattered, emitted;
};

// How a tentative collision is resolved: pbrt-v4's absorb / scatter / null choice, or the
// albedo-weighted choice the volumetric integrator makes (a real collision always scatters).
enum class Chooser { AbsorbScatterNull, AlbedoWeighted };

// One unidirectional walk along the ray: scores the first real scattering event (1 per
// unit weight), the escape, and medium emission, with spectral MIS weights.
WalkScores walk(const Medium& medium, const Ray& ray, float tMax, Pcg32& rng, TrackingWork& work,
                Chooser chooser = Chooser::AbsorbScatterNull) {
    const int hero = std::min(2, int(rng.nextFloat() * 3));
    SpectralMisPath path;
    WalkScores s;
    bool scattered = false, absorbed = false;
    const Rgb Tmaj = sampleMajorantWalk(
        medium, ray, 0.0f, tMax, hero, rng, work,
        [&](const Vec3&, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tm) {
            if (medium.isEmissive()) s.emitted += emissionAtCollision(ms, sigmaMaj, Tm, hero, path);
            const float u = rng.nextFloat();
            const MediumEvent e =
                chooser == Chooser::AlbedoWeighted
                    ? chooseCollisionAlbedoWeighted(ms, sigmaMaj, Tm, hero, u, path)
                    : chooseMediumEvent(ms, sigmaMaj, Tm, hero, u, path);
            switch (e) {
                case MediumEvent::Absorb:
                    absorbed = true;
                    return false;
                case MediumEvent::Scatter:
                    scattered = true;
                    return false;
                case MediumEvent::Null:
                    return true;
            }
            return false;
        });
    if (scattered) s.scattered = path.beta / path.rU.average();
    if (!scattered && !absorbed && !work.limitHit && applyEscape(Tmaj, hero, path))
        s.escaped = path.beta / path.rU.average();
    return s;
}

// With Chooser::AlbedoWeighted the first real collision always scatters and carries the
// albedo in its weight, so its expected score, albedo (1 - T), is the same; emission is
// checked only for the absorb / scatter / null walk (the integrator scores it identically
// for both choosers, before the choice).
void checkWalk(const Medium& medium, const Ray& ray, float tMax, const Rgb& T, const Rgb& albedo,
               const Rgb& emitted, const std::string& what,
               Chooser chooser = Chooser::AbsorbScatterNull) {
    Pcg32 rng(31, 7);
    TrackingWork work;
    std::vector<double> esc[3], sca[3], emi[3];
    for (int i = 0; i < 60000; ++i) {
        const WalkScores s = walk(medium, ray, tMax, rng, work, chooser);
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(s.escaped[c]) && std::isfinite(s.scattered[c]) &&
                        std::isfinite(s.emitted[c]));
            esc[c].push_back(s.escaped[c]);
            sca[c].push_back(s.scattered[c]);
            emi[c].push_back(s.emitted[c]);
        }
    }
    EXPECT_FALSE(work.limitHit);
    for (int c = 0; c < 3; ++c) {
        const std::string ch = what + " channel " + std::to_string(c);
        expectUnbiased(esc[c], T[c], ch + " escape (transmittance)");
        expectUnbiased(sca[c], albedo[c] * (1 - T[c]), ch + " first scattering");
        expectUnbiased(emi[c], emitted[c], ch + " emission");
    }
}

TEST(SpectralMis, HomogeneousChromaticWalkIsUnbiasedPerChannel) {
    const Rgb sigmaT(0.1f, 2.0f, 12.0f), albedo(0.9f, 0.5f, 0.2f), Le(1.0f, 2.0f, 0.5f);
    const auto medium =
        HomogeneousMedium::fromAlbedo(sigmaT, albedo, std::make_shared<IsotropicPhase>(), Le);
    const Ray ray{Vec3(0.0f), Vec3(0, 1, 0)};
    const float d = 0.6f;
    Rgb T, emitted;
    for (int c = 0; c < 3; ++c) {
        T[c] = std::exp(-sigmaT[c] * d);
        // Emission-only integral of sigma_a Le T over the segment, ended by the first real
        // event: int_0^d sigma_a Le exp(-sigma_t t) dt.
        emitted[c] = (1 - albedo[c]) * Le[c] * (1 - T[c]);
    }
    checkWalk(*medium, ray, d, T, albedo, emitted, "homogeneous");
}

TEST(SpectralMis, RampChromaticWalkIsUnbiasedPerChannel) {
    const Rgb scale(0.2f, 1.5f, 6.0f), albedo(0.9f, 0.5f, 0.2f);
    const test::RampMedium ramp(1.0f, 0.3f, 2.0f, scale, albedo, 10);
    const Ray ray{Vec3(0.02f, 0.3f, 0.4f), normalize(Vec3(1.0f, 0.4f, 0.3f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    Rgb T;
    for (int c = 0; c < 3; ++c)
        T[c] = float(std::exp(-ramp.opticalDepth(c, ray.o.x, ray.d.x, tMax)));
    checkWalk(*ramp.medium, ray, tMax, T, albedo, Rgb(0.0f), "ramp");
}

TEST(SpectralMis, AlbedoWeightedCollisionsAreUnbiasedPerChannel) {
    // chooseCollisionAlbedoWeighted, the integrator's choice, on a chromatic medium whose
    // majorant grid is fine enough that most walks span several segments.
    const Rgb scale(0.2f, 1.5f, 6.0f), albedo(0.9f, 0.5f, 0.05f);
    const test::RampMedium ramp(1.0f, 0.3f, 2.0f, scale, albedo, 10,
                                std::make_shared<IsotropicPhase>(), 16);
    const Ray ray{Vec3(0.02f, 0.3f, 0.4f), normalize(Vec3(1.0f, 0.4f, 0.3f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    Rgb T;
    for (int c = 0; c < 3; ++c)
        T[c] = float(std::exp(-ramp.opticalDepth(c, ray.o.x, ray.d.x, tMax)));
    checkWalk(*ramp.medium, ray, tMax, T, albedo, Rgb(0.0f), "ramp, albedo-weighted",
              Chooser::AlbedoWeighted);
    const Rgb sigmaT(0.1f, 2.0f, 12.0f);
    const auto homogeneous =
        HomogeneousMedium::fromAlbedo(sigmaT, albedo, std::make_shared<IsotropicPhase>());
    const float d = 0.6f;
    for (int c = 0; c < 3; ++c) T[c] = std::exp(-sigmaT[c] * d);
    checkWalk(*homogeneous, Ray{Vec3(0.0f), Vec3(0, 1, 0)}, d, T, albedo, Rgb(0.0f),
              "homogeneous, albedo-weighted", Chooser::AlbedoWeighted);
}

TEST(SpectralMis, AlbedoWeightedChoiceNeverAbsorbsAScatteringMedium) {
    // A real collision scatters with weight Tmaj sigma_s / (Tmaj sigma_t)[hero]; a null one
    // keeps Tmaj sigma_n / pdf. Absorb only where nothing scatters.
    MediumSample ms;
    ms.sigmaS = Rgb(1.0f, 0.5f, 0.25f);
    ms.sigmaA = Rgb(1.0f, 1.5f, 1.75f);
    const Rgb sigmaMaj(4.0f), Tmaj(0.5f);
    SpectralMisPath real;
    EXPECT_EQ(chooseCollisionAlbedoWeighted(ms, sigmaMaj, Tmaj, 0, 0.49f, real),
              MediumEvent::Scatter);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(real.beta[c], ms.sigmaS[c] / 2.0f);
    EXPECT_FLOAT_EQ(real.rU.average(), 1.0f);
    SpectralMisPath null;
    EXPECT_EQ(chooseCollisionAlbedoWeighted(ms, sigmaMaj, Tmaj, 0, 0.51f, null), MediumEvent::Null);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(null.beta[c], 1.0f);
    EXPECT_FLOAT_EQ(null.rL[0], 2.0f);
    MediumSample black;
    black.sigmaA = Rgb(2.0f);
    SpectralMisPath absorbed;
    EXPECT_EQ(chooseCollisionAlbedoWeighted(black, sigmaMaj, Tmaj, 1, 0.1f, absorbed),
              MediumEvent::Absorb);
}

TEST(SpectralMis, TentativeCollisionsFollowTheMajorantAcrossSegments) {
    // The walk draws one exponential optical depth per tentative collision and spends it
    // over the majorant segments. The first tentative collision must then have the
    // distribution 1 - exp(-tau_maj(t)) of the piecewise-constant hero majorant, with
    // collisions straddling segment boundaries; chi-square over distance bins and escape.
    const Rgb scale(0.4f, 1.5f, 3.0f);
    const test::RampMedium ramp(1.0f, 0.3f, 2.0f, scale, Rgb(0.6f), 12,
                                std::make_shared<IsotropicPhase>(), 24);
    const Ray ray{Vec3(0.02f, 0.3f, 0.4f), normalize(Vec3(1.0f, 0.4f, 0.3f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    for (int hero = 0; hero < 3; ++hero) {
        // The hero majorant's optical depth at bin edges, from the segments.
        constexpr int kBins = 40;
        std::vector<double> edgeDepth(kBins + 1, 0.0);
        MajorantIterator it = ramp.medium->majorants(ray, 0.0f, tMax);
        MajorantSegment seg;
        std::vector<MajorantSegment> segments;
        while (it.next(seg)) segments.push_back(seg);
        ASSERT_GT(segments.size(), 10u);
        const auto depthAt = [&](double t) {
            double tau = 0;
            for (const MajorantSegment& s : segments)
                tau += s.sigmaMaj[hero] * std::max(0.0, std::min<double>(t, s.tMax) - s.tMin);
            return tau;
        };
        for (int b = 0; b <= kBins; ++b)
            edgeDepth[size_t(b)] = depthAt(tMax * float(b) / float(kBins));
        Pcg32 rng(40 + hero, 3);
        TrackingWork work;
        constexpr int kWalks = 200000;
        std::vector<double> observed(kBins + 1, 0.0), expected(kBins + 1, 0.0);
        for (int i = 0; i < kWalks; ++i) {
            float tFirst = -1;
            sampleMajorantWalk(*ramp.medium, ray, 0.0f, tMax, hero, rng, work,
                               [&](const Vec3& p, const MediumSample&, const Rgb&, const Rgb&) {
                                   tFirst = dot(p - ray.o, ray.d);
                                   return false;
                               });
            const int bin = tFirst < 0 ? kBins : std::min(kBins - 1, int(tFirst / tMax * kBins));
            observed[size_t(bin)] += 1;
        }
        for (int b = 0; b < kBins; ++b)
            expected[size_t(b)] =
                kWalks * (std::exp(-edgeDepth[size_t(b)]) - std::exp(-edgeDepth[size_t(b) + 1]));
        expected[kBins] = kWalks * std::exp(-edgeDepth[kBins]);
        const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
        EXPECT_GT(r.pValue, 1e-4) << "hero " << hero << ": " << r.message;
    }
}

TEST(SpectralMis, ShadowRayTransmittanceIsUnbiasedPerChannel) {
    const Rgb scale(0.2f, 1.5f, 6.0f);
    const test::RampMedium ramp(1.0f, 0.3f, 2.0f, scale, Rgb(0.6f), 10);
    const Ray ray{Vec3(0.02f, 0.3f, 0.4f), normalize(Vec3(1.0f, 0.4f, 0.3f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    Pcg32 rng(32, 7);
    for (float threshold : {0.1f, 0.0f}) {
        TrackingWork work;
        std::vector<double> est[3];
        for (int i = 0; i < 60000; ++i) {
            const int hero = std::min(2, int(rng.nextFloat() * 3));
            const SpectralTransmittance st = spectralMisTransmittance(
                *ramp.medium, ray, 0.0f, tMax, hero, rng, work, TransmittanceRoulette{threshold});
            const Rgb T = st.Tray.isBlack() ? Rgb(0.0f) : st.Tray / st.rL.average();
            for (int c = 0; c < 3; ++c) {
                ASSERT_TRUE(std::isfinite(T[c]) && T[c] >= 0);
                est[c].push_back(T[c]);
            }
        }
        for (int c = 0; c < 3; ++c)
            expectUnbiased(est[c], std::exp(-ramp.opticalDepth(c, ray.o.x, ray.d.x, tMax)),
                           "shadow ray channel " + std::to_string(c) + " roulette " +
                               std::to_string(threshold));
    }
}

// In a homogeneous medium the shadow estimate is the closed form the walk averages to: per
// hero channel, the mean of the walk's light-sampling estimate Tray / avg(rL) and of its MIS
// estimate Tray / avg(rL + k rU) over a constant grid of the same coefficients (whose walk
// passes or ends at its first collision) equals the homogeneous medium's single value.
TEST(SpectralMis, HomogeneousShadowTransmittanceIsTheWalksExpectation) {
    const Rgb sigmaT(0.3f, 1.2f, 2.5f);
    const test::RampMedium constant(1.0f, 1.0f, 0.0f, sigmaT, Rgb(0.6f), 5);
    const HomogeneousMedium homogeneous(sigmaT * 0.4f, sigmaT * 0.6f,
                                        std::make_shared<IsotropicPhase>());
    const Ray ray{Vec3(0.1f, 0.45f, 0.3f), normalize(Vec3(1.0f, 0.2f, 0.35f))};
    const float tMax = test::exitDistance(ray, constant.L);
    const float k = 0.7f;  // a scatter pdf relative to the light pdf, for the MIS form
    Pcg32 rng(33, 7);
    for (int hero = 0; hero < 3; ++hero) {
        TrackingWork closedWork;
        const SpectralTransmittance exact =
            spectralMisTransmittance(homogeneous, ray, 0.0f, tMax, hero, rng, closedWork);
        EXPECT_EQ(closedWork.collisions, 0u);
        std::vector<double> lightOnly[3], mis[3];
        TrackingWork work;
        for (int i = 0; i < 60000; ++i) {
            const SpectralTransmittance st = spectralMisTransmittance(
                *constant.medium, ray, 0.0f, tMax, hero, rng, work, TransmittanceRoulette{0.0f});
            for (int c = 0; c < 3; ++c) {
                lightOnly[c].push_back(st.Tray.isBlack() ? 0.0 : st.Tray[c] / st.rL.average());
                mis[c].push_back(st.Tray.isBlack() ? 0.0
                                                   : st.Tray[c] / (st.rL + st.rU * k).average());
            }
        }
        for (int c = 0; c < 3; ++c) {
            const std::string what =
                "hero " + std::to_string(hero) + " channel " + std::to_string(c);
            expectUnbiased(lightOnly[c], exact.Tray[c] / exact.rL.average(), what + " light only");
            expectUnbiased(mis[c], exact.Tray[c] / (exact.rL + exact.rU * k).average(),
                           what + " MIS");
        }
    }
}

}  // namespace
}  // namespace ears
