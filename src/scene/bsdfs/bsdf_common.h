// Small helpers shared by the BSDF implementations.
#pragma once

#include "core/rgb.h"

namespace ears {

// Per-channel clamp to [0, 1] (the albedo handed to classic Russian roulette).
inline Rgb clamp01(const Rgb& c) {
    return {clampValue(c.r, 0.0f, 1.0f), clampValue(c.g, 0.0f, 1.0f), clampValue(c.b, 0.0f, 1.0f)};
}

}  // namespace ears
