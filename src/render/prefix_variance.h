// The variance of a camera sample that no Russian roulette or splitting decision can touch:
// V1 = Var(E[estimate | prefix]), the prefix being the path up to the first vertex at
// which a method decides. Every RRS method is unbiased given the prefix, so every method's
// variance per camera sample is at least V1 (tests/bench/rrs_headroom.cpp measures it).
//
// The measurement splits each camera sample into n continuations at that vertex. With w an
// unbiased estimate of one continuation's variance (the sample variance of the n
// continuations' contributions), Var(estimate) = V1 + E[w] / n, so per pixel
//     V1_p = Var_p(estimate) - mean_p(w) / n.
// Variances are relative, as relMSE (render/image_metrics.h): per channel divided by
// I^2 + 0.01 with I a reference, and averaged over the channels.
#pragma once

#include <cstddef>
#include <vector>

#include "core/rgb.h"

namespace ears {

// One pixel's measurement.
struct PixelSplitVariance {
    double variance = 0;  // the sample variance of its camera samples' estimates
    double within = 0;    // the mean of w over its camera samples (0 where none split)
};

struct PrefixVarianceEstimate {
    double v1 = 0;                    // the mean over pixels of V1_p
    double v1StandardError = 0;       // of that mean, from the spread over pixels
    double splitVariance = 0;         // the mean of Var_p(estimate), with n continuations
    double continuationVariance = 0;  // E[w]: one continuation's variance
    size_t pixels = 0;                // the pixels kept
};

// w for one split vertex: the sample variance of its n >= 2 continuations' contributions,
// from their sums and sums of squares per channel, each contribution weighted by `weight`
// (the relative prefix weight: throughput x relativeErrorScale(reference)); the mean over
// the channels.
double continuationSampleVariance(const Rgb& sum, const Rgb& sumSq, int n, const Rgb& weight);

// V1 over the image from every pixel's measurement with n continuations per split,
// discarding the `discardFraction` of pixels with the largest variance (relMSE's discard).
PrefixVarianceEstimate estimatePrefixVariance(std::vector<PixelSplitVariance> pixels, int n,
                                              double discardFraction = 1e-4);

}  // namespace ears
