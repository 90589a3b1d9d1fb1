// The weight window of ADRRS (Vorba & Krivanek 2016): a continuation's expected contribution
// relative to the pixel is kept inside [lower, upper] by roulette below and splitting above.
// The learning methods' shadow-walk roulette uses the same lower edge
// (RrsPolicy::shadowRouletteEdge).
#pragma once

namespace ears {

// Ratio s = 5 around the expected value 1: [2/(1+s), 2s/(1+s)].
struct WeightWindow {
    double lower = 2.0 / 6.0;
    double upper = 10.0 / 6.0;
};

}  // namespace ears
