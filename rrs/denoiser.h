// A feature-guided denoiser for the EARS pixel estimate (the surrogate of the ground truth
// in the relative variance; Rath et al. use OIDN, which has no Debian package). It only
// has to be a good coarse surrogate: see docs/denoiser.md.
//
// Method: edge-avoiding a-trous wavelet filtering (Dammertz et al. 2010) with the
// variance-guided colour weight of SVGF (Schied et al. 2017), applied to the irradiance
// (colour / albedo) so that texture detail carried by the albedo buffer is kept exactly.
#pragma once

#include "core/image.h"

namespace ears {

struct DenoiserParams {
    int levels = 5;             // a-trous levels, tap spacing 1, 2, 4, ... (footprint 4 * 2^levels)
    float colorSigma = 2.0f;    // colour edge-stopping, in noise standard deviations
    float normalSigma = 0.15f;  // normal edge-stopping: |n_p - n_q| at which the weight is 1/e
    float albedoSigma = 0.05f;  // albedo edge-stopping (absolute, per channel mean)
};

// `color`: the noisy image. `albedo`, `normal`: feature buffers of the same size (either
// may be empty: its edge-stopping term is then dropped). `variance`: per-pixel variance of
// `color` (per channel); empty -> estimated from each pixel's 3 x 3 neighbourhood.
// Throws std::invalid_argument on mismatching sizes.
Image denoise(const Image& color, const Image& albedo, const Image& normal, const Image& variance,
              const DenoiserParams& params = {});

}  // namespace ears
