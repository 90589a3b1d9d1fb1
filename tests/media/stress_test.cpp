// Numerical stress: extinction 1e-6 .. 1e6 per world unit, albedo 0 and 1 - 1e-6,
// g = +/-0.999, scene scales 1e-3 .. 1e4. Every estimator must stay finite and
// non-negative, transmittance in [0, 1], and the work per path bounded by the limit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/homogeneous_medium.h"
#include "media/reference_tracking.h"
#include "media_test_util.h"

namespace ears {
namespace {

bool finiteNonNegative(const Rgb& v) { return v.isFinite() && v.r >= 0 && v.g >= 0 && v.b >= 0; }

// A multiple-scattering random walk inside the box [0, L]^3 with spectral MIS weights;
// returns false if anything became NaN/Inf or negative.
bool randomWalk(const Medium& medium, float L, Pcg32& rng, TrackingWork& work, int maxDepth,
                int& depthReached) {
    Ray ray{Vec3(0.5f * L), squareToUniformSphere(rng.next2D())};
    const int hero = std::min(2, int(rng.nextFloat() * 3));
    SpectralMisPath path;
    Rgb L_e(0.0f);
    for (int depth = 0; depth < maxDepth; ++depth) {
        depthReached = depth;
        const float tMax = test::exitDistance(ray, L);
        if (!(tMax > 0) || !std::isfinite(tMax)) return false;
        bool scattered = false, absorbed = false;
        Vec3 scatterPoint;
        const Rgb Tmaj = sampleMajorantWalk(
            medium, ray, 0.0f, tMax, hero, rng, work,
            [&](const Vec3& p, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb& Tm) {
                L_e += emissionAtCollision(ms, sigmaMaj, Tm, hero, path);
                const MediumEvent e =
                    chooseMediumEvent(ms, sigmaMaj, Tm, hero, rng.nextFloat(), path);
                if (e == MediumEvent::Absorb) absorbed = true;
                if (e == MediumEvent::Scatter) scattered = true, scatterPoint = p;
                return e == MediumEvent::Null;
            });
        if (!finiteNonNegative(Tmaj) || !finiteNonNegative(path.beta) ||
            !finiteNonNegative(path.rU) || !finiteNonNegative(path.rL) || !L_e.isFinite())
            return false;
        if (work.limitHit || absorbed) return true;
        if (!scattered) {
            applyEscape(Tmaj, hero, path);
            return finiteNonNegative(path.beta) && finiteNonNegative(path.rU);
        }
        ++work.realCollisions;
        const PhaseSample ps = medium.phase().sample(-ray.d, rng.next2D());
        if (!isFinite(ps.wi) || !(ps.pdf > 0) || !std::isfinite(ps.pdf)) return false;
        // Keep the point strictly inside the box despite float rounding at large scales.
        for (int a = 0; a < 3; ++a) scatterPoint[a] = clampValue(scatterPoint[a], 0.0f, L);
        ray = Ray{scatterPoint, ps.wi};
    }
    return true;
}

TEST(MediaStress, ExtremeCoefficientsScalesAndPhasesStayFiniteAndBounded) {
    Pcg32 rng(41, 9);
    const std::vector<float> sigmas = {1e-6f, 1e-2f, 1.0f, 1e3f, 1e6f};
    const std::vector<float> albedos = {0.0f, 1.0f - 1e-6f};
    const std::vector<float> gs = {-0.999f, 0.0f, 0.999f};
    const std::vector<float> scales = {1e-3f, 1.0f, 1e4f};
    const uint64_t limit = 20000;
    int cases = 0, deepestWalk = 0;
    uint64_t mostWork = 0;
    for (float sigma : sigmas)
        for (float albedo : albedos)
            for (float g : gs)
                for (float L : scales)
                    for (bool heterogeneous : {false, true}) {
                        const PhaseRef phase = std::make_shared<HenyeyGreenstein>(g);
                        std::shared_ptr<const Medium> medium;
                        std::unique_ptr<test::RampMedium> ramp;
                        if (heterogeneous) {
                            ramp = std::make_unique<test::RampMedium>(
                                L, 0.1f, 1.0f, Rgb(sigma, 0.5f * sigma, 2.0f * sigma), Rgb(albedo),
                                6, phase);
                            medium = ramp->medium;
                        } else {
                            medium = HomogeneousMedium::fromAlbedo(
                                Rgb(sigma, 0.5f * sigma, 2.0f * sigma), Rgb(albedo), phase,
                                Rgb(0.3f));
                        }
                        const std::string what = "sigma " + std::to_string(sigma) + " albedo " +
                                                 std::to_string(albedo) + " g " +
                                                 std::to_string(g) + " L " + std::to_string(L) +
                                                 (heterogeneous ? " grid" : " homogeneous");
                        for (int i = 0; i < 20; ++i) {
                            TrackingWork work;
                            work.limit = limit;
                            int depth = 0;
                            ASSERT_TRUE(randomWalk(*medium, L, rng, work, 64, depth)) << what;
                            ASSERT_LE(work.collisions, limit) << what;
                            deepestWalk = std::max(deepestWalk, depth);
                            mostWork = std::max(mostWork, work.collisions);
                            // Shadow rays from the centre to a face.
                            const Ray ray{Vec3(0.5f * L), squareToUniformSphere(rng.next2D())};
                            const float tMax = test::exitDistance(ray, L);
                            TrackingWork shadow;
                            shadow.limit = limit;
                            const Rgb a =
                                ratioTrackingTransmittance(*medium, ray, 0, tMax, rng, shadow);
                            const Rgb b = estimateTransmittance(*medium, ray, 0, tMax, rng, shadow);
                            const SpectralTransmittance st =
                                spectralMisTransmittance(*medium, ray, 0, tMax, i % 3, rng, shadow);
                            const FreeFlightSample ff =
                                deltaTrack(*medium, ray, 0, tMax, i % 3, rng, shadow);
                            for (const Rgb& T : {a, b}) {
                                ASSERT_TRUE(finiteNonNegative(T)) << what;
                                ASSERT_LE(T.maxValue(), 1.0f + 1e-5f) << what;
                            }
                            ASSERT_TRUE(finiteNonNegative(st.Tray) && finiteNonNegative(st.rL) &&
                                        finiteNonNegative(st.rU))
                                << what;
                            if (ff.collided) {
                                ASSERT_TRUE(ff.t >= 0 && ff.t <= tMax) << what;
                            }
                            ASSERT_LE(shadow.collisions, limit) << what;
                        }
                        ++cases;
                    }
    EXPECT_EQ(cases, 180);
    // The dense, nearly white cases really do walk to the depth bound.
    EXPECT_EQ(deepestWalk, 63);
    EXPECT_GT(mostWork, 63u);
}

TEST(MediaStress, DenseHomogeneousTransmittanceNeedsNoLookups) {
    // Closed form even at sigma_t = 1e6 over 1e4 units: exactly zero, no work, no NaN.
    const auto medium =
        HomogeneousMedium::fromAlbedo(Rgb(1e6f), Rgb(0.5f), std::make_shared<IsotropicPhase>());
    Pcg32 rng(42, 1);
    TrackingWork work;
    const Ray ray{Vec3(0.0f), Vec3(1, 0, 0)};
    EXPECT_EQ(estimateTransmittance(*medium, ray, 0.0f, 1e4f, rng, work), Rgb(0.0f));
    EXPECT_EQ(estimateTransmittance(*medium, ray, 0.0f, kInfinity, rng, work), Rgb(0.0f));
    EXPECT_EQ(work.collisions, 0u);
    const auto clear =
        HomogeneousMedium::fromAlbedo(Rgb(0.0f), Rgb(0.5f), std::make_shared<IsotropicPhase>());
    EXPECT_EQ(estimateTransmittance(*clear, ray, 0.0f, kInfinity, rng, work), Rgb(1.0f));
    const Rgb Tm = sampleMajorantWalk(
        *clear, ray, 0.0f, kInfinity, 0, rng, work,
        [](const Vec3&, const MediumSample&, const Rgb&, const Rgb&) { return true; });
    EXPECT_EQ(Tm, Rgb(1.0f));
}

}  // namespace
}  // namespace ears
