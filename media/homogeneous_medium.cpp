#include "media/homogeneous_medium.h"

#include <cmath>
#include <stdexcept>

namespace ears {

namespace {
void checkCoefficient(const Rgb& v, const char* what) {
    for (int c = 0; c < 3; ++c)
        if (!(v[c] >= 0.0f) || !std::isfinite(v[c]))
            throw std::invalid_argument(std::string(what) + " must be finite and non-negative");
}
}  // namespace

HomogeneousMedium::HomogeneousMedium(const Rgb& sigmaA, const Rgb& sigmaS, PhaseRef phase,
                                     const Rgb& Le)
    : Medium(MediumKind::Homogeneous, std::move(phase)) {
    checkCoefficient(sigmaA, "sigma_a");
    checkCoefficient(sigmaS, "sigma_s");
    checkCoefficient(Le, "emitted radiance");
    sample_.sigmaA = sigmaA;
    sample_.sigmaS = sigmaS;
    sample_.Le = Le;
    sigmaT_ = sigmaA + sigmaS;
}

std::shared_ptr<HomogeneousMedium> HomogeneousMedium::fromAlbedo(const Rgb& sigmaT,
                                                                 const Rgb& albedo, PhaseRef phase,
                                                                 const Rgb& Le) {
    checkCoefficient(sigmaT, "sigma_t");
    Rgb a;
    for (int c = 0; c < 3; ++c) a[c] = clampValue(albedo[c], 0.0f, 1.0f);
    const Rgb sigmaS = sigmaT * a;
    Rgb sigmaA = sigmaT - sigmaS;
    for (int c = 0; c < 3; ++c) sigmaA[c] = std::max(sigmaA[c], 0.0f);
    return std::make_shared<HomogeneousMedium>(sigmaA, sigmaS, std::move(phase), Le);
}

Bounds3 HomogeneousMedium::bounds() const {
    Bounds3 b;
    b.lo = Vec3(-kInfinity);
    b.hi = Vec3(kInfinity);
    return b;
}

}  // namespace ears
