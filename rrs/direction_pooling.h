// Whether a medium node of the statistics cache decides from its direction bins, or from
// all its directions pooled (CacheParams::adaptiveMediumPooling).
//
// A bin that lacks the samples to be used at a node falls back to the same bin of a
// coarser node; pooling the directions instead makes the node usable with a sixteenth of
// the samples per bin. So the choice is between directional and spatial resolution, and
// which one the in-scattered radiance needs depends on the scene, not on the phase
// function alone: in a thin cloud lit by the sun it follows the sun's direction through
// the forward lobe, in a dense cloud of the same phase function it falls steeply with
// the depth into the cloud (docs/performance.md measures both). A test of whether the
// bins differ does not decide it: they do differ, in both clouds.
//
// So the cache asks which of the two predicted the node's next samples better. After a
// rebuild the node records, per bin, the second moment E[Lr^2] that the bin's vertices
// decide from (its own or a coarser node's bin, `directional`) and the node's pooled
// second moment (`pooled`). The next iteration's samples of bin b, n_b of them with mean
// m_b of Lr^2, then score
//   n_b (pooled - m_b)^2 - n_b (directional_b - m_b)^2,
// whose expectation is n_b [(pooled - mu_b)^2 - (directional_b - mu_b)^2] for the bin's
// true second moment mu_b: the noise of m_b adds sigma_b^2 to both terms and cancels.
// Summed over the bins and over the iterations (decayed as the cache's history), a
// positive score says that the bins predict better, a negative one that pooling does.
// The second moment is what EARS' factors are made of; a wrong one costs efficiency,
// never the estimator's mean.
#pragma once

#include <span>

namespace ears {

// One bin's count and sum of Lr^2 (the mean over the colour channels).
struct BinSecondMoment {
    double count = 0;
    double sumSq = 0;
};

// The score the samples `iteration` (per bin) add: the squared error of `pooled` minus
// that of `directional` (per bin; a NaN bin is skipped) as predictions of their second
// moments. Written n (P^2 - D^2) - 2 (P - D) sum, so that a bin needs no division.
double poolingScoreChange(std::span<const float> directional, float pooled,
                          std::span<const BinSecondMoment> iteration);

}  // namespace ears
