// Spectral MIS (hero channel with rescaled path probabilities): per-channel unbiasedness of
// transmittance, collision and emission estimates in strongly chromatic media.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "media/homogeneous_medium.h"
#include "media/tracking.h"
#include "media_test_util.h"

namespace ears {
namespace {

using test::expectUnbiased;

struct WalkScores {
    Rgb escaped, scattered, emitted;
};

// One unidirectional walk along the ray: scores the first real scattering event (1 per
// unit weight), the escape, and medium emission, with spectral MIS weights.
WalkScores walk(const Medium& medium, const Ray& ray, float tMax, Pcg32& rng, TrackingWork& work) {
    const int hero = std::min(2, int(rng.nextFloat() * 3));
    SpectralMisPath path;
    WalkScores s;
    bool scattered = false, absorbed = false;
    const Rgb Tmaj = sampleMajorantWalk(
        medium, ray, 0.0f, tMax, hero, rng, work,
        [&](const Vec3&, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tm) {
            if (medium.isEmissive()) s.emitted += emissionAtCollision(ms, sigmaMaj, Tm, hero, path);
            switch (chooseMediumEvent(ms, sigmaMaj, Tm, hero, rng.nextFloat(), path)) {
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

void checkWalk(const Medium& medium, const Ray& ray, float tMax, const Rgb& T, const Rgb& albedo,
               const Rgb& emitted, const std::string& what) {
    Pcg32 rng(31, 7);
    TrackingWork work;
    std::vector<double> esc[3], sca[3], emi[3];
    for (int i = 0; i < 60000; ++i) {
        const WalkScores s = walk(medium, ray, tMax, rng, work);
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

}  // namespace
}  // namespace ears
