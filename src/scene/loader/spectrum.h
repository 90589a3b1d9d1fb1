// Conversion of sampled spectra (Mitsuba's `wavelength:value` lists) to linear sRGB.
#pragma once

#include <utility>
#include <vector>

#include "core/rgb.h"

namespace ears {

// CIE 1931 2-degree colour matching functions, analytic multi-lobe fit of Wyman, Sloan and
// Shirley 2013 ("Simple Analytic Approximations to the CIE XYZ Color Matching Functions").
float cieX(float lambdaNm);
float cieY(float lambdaNm);
float cieZ(float lambdaNm);

// A piecewise-linear spectrum through (wavelength nm, value) samples, zero outside the
// sampled range, integrated against the CMFs and converted to linear sRGB. Each channel is
// normalised so that the constant spectrum 1 maps to RGB (1, 1, 1) (illuminant E as white),
// which is how Mitsuba's RGB mode treats reflectance and radiance spectra.
// The samples must be sorted by wavelength; fewer than two samples give their constant.
Rgb sampledSpectrumToRgb(const std::vector<std::pair<float, float>>& samples);

}  // namespace ears
