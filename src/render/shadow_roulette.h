// Roulette of light samples relative to the pixel (docs/media.md, "Shadow-walk roulette
// relative to the pixel"): the weight window of ADRRS applied to next-event estimation.
#pragma once

#include "core/rgb.h"
#include "core/rng.h"

namespace ears {

// How a light sample and its shadow ray's transmittance walks roulette.
struct ShadowRoulette {
    // 0: no roulette before tracing, and a walk compares its own estimate with
    // kShadowRouletteThreshold (classic, none, and the learning methods while they
    // pre-train). > 0 (RrsPolicy::shadowRouletteEdge): the light sample's expected
    // contribution relative to the pixel, relativeScale times its unoccluded contribution
    // times the estimate, is held at or above this edge by roulette below it. A light
    // sample whose unoccluded contribution is already below the edge is rouletted before
    // it is traced (lightSampleSurvivalWeight).
    float edge = 0.0f;
    // Per channel, what turns the light sample's estimate into a fraction of the pixel
    // estimate: relativeErrorScale(I~) for VolumeLighting, whose estimates carry the path
    // weight; that times the path weight for SurfaceLighting, whose estimates do not.
    Rgb relativeScale{1.0f};
};

// The fixed threshold on a shadow walk's estimate.
inline constexpr float kShadowRouletteThreshold = 0.05f;

// The threshold a walk's own estimate is compared with, when the light sample's unoccluded
// contribution relative to the pixel is `relativeUnoccluded` and the walks before this one
// on the same shadow ray have brought the contribution to the fraction `fractionSoFar` of
// it; `walkStart` is the walk's estimate before its first collision (1 for ratio tracking,
// 1/2 for the spectral-MIS walk, whose estimate is Tray / average(rL + rU)). Falls back to
// the fixed threshold where the relative value is not a positive finite number.
float shadowWalkThreshold(const ShadowRoulette& rule, float relativeUnoccluded, float fractionSoFar,
                          float walkStart);

// Before a light sample is traced: 1 when it is worth at least the edge unoccluded (or no
// rule applies); otherwise it survives with probability q = relativeUnoccluded / edge and
// the survivor is weighted 1 / q, and 0 is returned for a rouletted sample. Draws a random
// number only when it roulettes.
float lightSampleSurvivalWeight(const ShadowRoulette& rule, float relativeUnoccluded, Pcg32& rng);

}  // namespace ears
