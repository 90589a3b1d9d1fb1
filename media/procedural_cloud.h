// A procedural cumulus-like density field, so the project can ship a heterogeneous cloud
// scene without shipping a large VDB: `ears generate-cloud` writes it as an OpenVDB file.
#pragma once

#include <cstdint>

#include "media/dense_grid.h"

namespace ears {

struct CloudParams {
    int resolution = 96;  // voxels along the longest axis
    uint64_t seed = 7;
    float coverage = 0.55f;  // higher: fuller cloud
    int octaves = 5;
};

// Density in [0, 1] on a box of aspect 2 : 1 : 1.4 (x : y : z): a few overlapping
// ellipsoidal puffs eroded by fractal value noise, with a flattened base as real cumulus
// have. Deterministic for a given seed.
DenseGrid makeCloudDensity(const CloudParams& params);

}  // namespace ears
