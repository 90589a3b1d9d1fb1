// Shared helpers for the media tests: analytic test media and unbiasedness checks.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/homogeneous_medium.h"
#include "media/phase_function.h"
#include "support/statistics.h"

namespace ears::test {

// Per-check two-sided level: with ~60 mean checks in this executable the family-wise
// false-alarm rate stays below ~6e-4.
inline constexpr double kMeanTestLevel = 1e-5;

// Checks that the sample mean of `values` matches `truth` within what its sample variance
// allows (z-test). A zero-variance estimator must match to float precision.
inline void expectUnbiased(const std::vector<double>& values, double truth,
                           const std::string& what) {
    const MeanEstimate m = meanAndError(values);
    if (m.standardError == 0) {
        EXPECT_NEAR(m.mean, truth, 1e-5 * std::fabs(truth) + 1e-7) << what;
        return;
    }
    const double z = (m.mean - truth) / m.standardError;
    EXPECT_GT(twoSidedNormalP(z), kMeanTestLevel)
        << what << ": mean " << m.mean << " +- " << m.standardError << ", expected " << truth
        << " (z = " << z << ")";
}

// A density that is linear in world x over the box [0, L]^3:
//   sigma_t,c(x) = scale_c * (a + b x / L),
// stored on a node-centred grid, where trilinear interpolation reproduces it exactly.
struct RampMedium {
    float L = 1, a = 0.2f, b = 1.0f;
    Rgb scale{1.0f};
    Rgb albedo{0.7f};
    std::shared_ptr<HeterogeneousMedium> medium;

    // `majorantResolution`: cells per axis of the majorant grid (0: the adaptive default).
    RampMedium(float L_, float a_, float b_, const Rgb& scale_, const Rgb& albedo_, int res = 9,
               PhaseRef phase = std::make_shared<IsotropicPhase>(), int majorantResolution = 0)
        : L(L_), a(a_), b(b_), scale(scale_), albedo(albedo_) {
        std::vector<float> data;
        const bool chromatic = !(scale.r == scale.g && scale.g == scale.b);
        for (int z = 0; z < res; ++z)
            for (int y = 0; y < res; ++y)
                for (int x = 0; x < res; ++x) {
                    const float v = a + b * float(x) / float(res - 1);
                    if (chromatic) {
                        for (int c = 0; c < 3; ++c) data.push_back(v * scale[c]);
                    } else {
                        data.push_back(v);
                    }
                }
        auto grid = std::make_shared<DenseGrid>(res, res, res, chromatic ? 3 : 1, std::move(data));
        HeterogeneousMediumDesc desc;
        desc.density = GridField(grid, Transform::scale(Vec3(L)), SampleLayout::NodeCentred);
        desc.scale = chromatic ? 1.0f : scale.r;
        desc.albedo = GridField::constant(albedo);
        desc.phase = std::move(phase);
        desc.majorantResolution = majorantResolution;
        medium = std::make_shared<HeterogeneousMedium>(std::move(desc));
    }

    // Optical depth from t = 0 to t along a ray with origin x coordinate x0 and direction
    // x component dx (the ray must stay inside the box).
    double opticalDepth(int c, double x0, double dx, double t) const {
        return scale[c] * ((a + b * x0 / L) * t + b * dx * t * t / (2.0 * L));
    }
};

// Parameter t at which a ray inside the box [0, L]^3 leaves it.
inline float exitDistance(const Ray& ray, float L) {
    float t = kInfinity;
    for (int a = 0; a < 3; ++a) {
        if (ray.d[a] > 0) t = std::min(t, (L - ray.o[a]) / ray.d[a]);
        if (ray.d[a] < 0) t = std::min(t, -ray.o[a] / ray.d[a]);
    }
    return t;
}

// The r-th of a set of rays for checking majorants: from a random point of `box` grown by a
// fifth on each side, in a random direction, or along an axis for every tenth.
inline Ray rayAroundBox(const Bounds3& box, int r, Pcg32& rng) {
    const Vec3 o = box.lo + (box.hi - box.lo) * Vec3(rng.nextFloat() * 1.4f - 0.2f,
                                                     rng.nextFloat() * 1.4f - 0.2f,
                                                     rng.nextFloat() * 1.4f - 0.2f);
    Vec3 d = squareToUniformSphere(rng.next2D());
    if (r % 10 == 0) d = Vec3(0, 0, 0), d[r % 3] = (r % 20 == 0) ? 1.0f : -1.0f;
    return Ray{o, d};
}

}  // namespace ears::test
