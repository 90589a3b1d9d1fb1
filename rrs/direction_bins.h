// How finely the statistics cache bins the arriving direction at a medium vertex, from
// the medium's phase function. The in-scattered radiance a medium vertex estimates depends
// on the arriving direction only through the phase function, so an isotropic medium needs
// one bin (and gets 16x the samples per bin), and the resolution grows as the lobe narrows.
//
// The thresholds come from a model of the worst case, a single directional light seen
// through single scattering: there Lr ~ p(arriving, light), the EARS factor of a bin
// ~ sqrt(its mean of p^2), and a vertex decided with a factor x times its optimum keeps a
// fraction 2 / (x + 1/x) of the efficiency. Against 4 x 4 bins, pooling every direction
// into one bin loses at most 5 % of the efficiency for |g| <= 0.2, and 2 x 2 bins lose at most
// 5 % for |g| <= 0.3 (tests/rrs/direction_bins_test.cpp computes the losses and checks the
// thresholds against them). Real lighting is more diffuse than one directional light, so
// the losses there are smaller. These are the bins medium vertices splat into; each medium
// node of the cache may still decide from all of them pooled (rrs/direction_pooling.h).
#pragma once

#include <cmath>

namespace ears {

// Surface vertices: 4 x 4 bins, as the EARS authors (of the arriving direction, or of a
// diffuse surface's side normal: render/surface_bin_direction.h).
inline constexpr int kSurfaceDirectionResolution = 4;

inline constexpr float kOneBinMaxAbsG = 0.2f;
inline constexpr float kFourBinsMaxAbsG = 0.3f;

// Bins per axis of the cylindrical equal-area direction histogram (1, 2 or 4).
// `anisotropy` is PhaseFunction::anisotropy(): |g| for one lobe, the sharpest lobe's |g|
// for a mixture.
inline int directionResolutionForPhase(float anisotropy) {
    const float g = std::fabs(anisotropy);
    if (g <= kOneBinMaxAbsG) return 1;
    if (g <= kFourBinsMaxAbsG) return 2;
    return 4;
}

}  // namespace ears
