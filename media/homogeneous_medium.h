// A medium with constant coefficients: free-flight distances and transmittance are closed
// form, and its majorant is one segment with sigma_maj = sigma_min = sigma_t.
#pragma once

#include "media/medium.h"

namespace ears {

class HomogeneousMedium final : public Medium {
public:
    // Coefficients per world unit (any scale already applied). `Le` is the emitted
    // radiance (source term sigma_a * Le). Throws std::invalid_argument on negative or
    // non-finite values.
    HomogeneousMedium(const Rgb& sigmaA, const Rgb& sigmaS, PhaseRef phase,
                      const Rgb& Le = Rgb(0.0f));
    // From extinction and single-scattering albedo (Mitsuba 3 spelling).
    static std::shared_ptr<HomogeneousMedium> fromAlbedo(const Rgb& sigmaT, const Rgb& albedo,
                                                         PhaseRef phase, const Rgb& Le = Rgb(0.0f));

    std::string typeName() const override { return "homogeneous"; }
    bool isHomogeneous() const override { return true; }
    bool isEmissive() const override { return !sample_.Le.isBlack(); }
    MediumSample at(const Vec3&) const override { return sample_; }
    MajorantIterator majorants(const Ray&, float tMin, float tMax) const override {
        return MajorantIterator::single(tMin, tMax, sigmaT_, sigmaT_);
    }
    Bounds3 bounds() const override;

    const Rgb& sigmaT() const { return sigmaT_; }

private:
    MediumSample sample_;
    Rgb sigmaT_;
};

}  // namespace ears
