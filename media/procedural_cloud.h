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
    // More than 1: a cloudscape of this many smaller clouds on a jittered lattice in x and
    // z at random heights, each zero beyond its puffs (sparse), instead of one cloud
    // filling the box with haze around it.
    int clouds = 1;
};

// Density in [0, 1] on a box of aspect 2 : 1 : 1.4 (x : y : z): a few overlapping
// ellipsoidal puffs eroded by fractal value noise, with a flattened base as real cumulus
// have. Deterministic for a given seed.
DenseGrid makeCloudDensity(const CloudParams& params);

// Voxels per axis of the cloud for `params` (x, y, z).
void cloudResolution(const CloudParams& params, int res[3]);

// The same density, one 8^3 brick at a time (brick (bx, by, bz) holds voxels 8 bx .. 8 bx + 7
// per axis, x fastest), for clouds too large to hold densely. Returns false, leaving
// `values` untouched, when the brick is certainly empty (beyond the puffs' reach or below
// the base), without evaluating the noise.
bool makeCloudBrick(const CloudParams& params, int bx, int by, int bz, float* values);

}  // namespace ears
