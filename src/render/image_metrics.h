// Error of a rendering against a reference image.
#pragma once

#include "core/image.h"

namespace ears {

// Relative MSE: mean over pixels of the channel-averaged (I - R)^2 / (R^2 + epsilon),
// discarding the `discardFraction` of pixels with the highest error (the EARS paper drops
// 0.01 %, i.e. 1e-4, to be robust to a few fireflies). Throws on mismatching sizes.
double relativeMse(const Image& image, const Image& reference, double discardFraction = 1e-4,
                   double epsilon = 1e-2);

// Per pixel, the channel-averaged relative squared error (I - R)^2 / (R^2 + epsilon) of
// relativeMse, in all three channels (a non-finite pixel gets 1e30). Throws on mismatching
// sizes.
Image relativeErrorImage(const Image& image, const Image& reference, double epsilon = 1e-2);

// Plain MSE over every pixel and channel (no discard); a non-finite pixel makes it infinite.
// Throws on mismatching sizes.
double meanSquaredError(const Image& image, const Image& reference);

}  // namespace ears
