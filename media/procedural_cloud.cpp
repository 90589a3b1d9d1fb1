#include "media/procedural_cloud.h"

#include <cmath>
#include <vector>

#include "core/math.h"
#include "core/rng.h"

namespace ears {

namespace {

// Value noise on an integer lattice, hashed so it needs no tables.
float latticeValue(int x, int y, int z, uint64_t seed) {
    const uint64_t h = mixBits(seed ^ (uint64_t(uint32_t(x)) * 0x9e3779b97f4a7c15ULL) ^
                               (uint64_t(uint32_t(y)) * 0xc2b2ae3d27d4eb4fULL) ^
                               (uint64_t(uint32_t(z)) * 0x165667b19e3779f9ULL));
    return float(h >> 40) * (1.0f / float(1ULL << 24));
}

float smooth(float t) { return t * t * (3 - 2 * t); }

float valueNoise(float x, float y, float z, uint64_t seed) {
    const int xi = int(std::floor(x)), yi = int(std::floor(y)), zi = int(std::floor(z));
    const float tx = smooth(x - float(xi)), ty = smooth(y - float(yi)), tz = smooth(z - float(zi));
    float result = 0;
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
                const float w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
                result += w * latticeValue(xi + dx, yi + dy, zi + dz, seed);
            }
    return result;
}

float fbm(float x, float y, float z, int octaves, uint64_t seed) {
    float sum = 0, amplitude = 0.5f, frequency = 1;
    for (int o = 0; o < octaves; ++o) {
        sum +=
            amplitude * valueNoise(x * frequency, y * frequency, z * frequency, seed + uint64_t(o));
        amplitude *= 0.5f;
        frequency *= 2.03f;  // not exactly 2: avoids aligned lattice artefacts
    }
    return sum;
}

// Puffs in unit-box coordinates (x, y, z in [0,1]), radius relative to the box.
struct Puff {
    float x, y, z, r;
};
constexpr Puff kPuffs[] = {{0.5f, 0.42f, 0.5f, 0.30f},
                           {0.30f, 0.38f, 0.45f, 0.22f},
                           {0.70f, 0.40f, 0.55f, 0.24f},
                           {0.45f, 0.62f, 0.5f, 0.20f},
                           {0.60f, 0.58f, 0.42f, 0.17f}};
// World-proportional extent of the unit box, so that puffs are round.
constexpr float kExtent[3] = {2.0f, 1.0f, 1.4f};
// Distances along y are stretched by this (flattened puffs).
constexpr float kYStretch = 1.3f;
// Below this height (unit box) the density is zero; it fades in over kBaseFade.
constexpr float kBase = 0.18f, kBaseFade = 0.12f;

// Largest value of the puff shape over all puffs at a world-proportional point; negative
// far from every puff.
float puffShape(float px, float py, float pz) {
    float shape = -kInfinity;
    for (const Puff& p : kPuffs) {
        const float dx = px - p.x * kExtent[0], dy = (py - p.y * kExtent[1]) * kYStretch,
                    dz = pz - p.z * kExtent[2];
        const float d = std::sqrt(dx * dx + dy * dy + dz * dz) / (p.r * 2.0f);
        shape = std::max(shape, 1.0f - d);
    }
    return shape;
}

// Where one cloud sits: its unit box is the grid's unit box scaled by `scale` about the
// corner `offset`. The default single cloud fills the grid and clamps its shape at 0, so
// that noise alone puts thin haze around it; the clouds of a cloudscape do not, so that
// they are sparse (zero beyond their puffs' reach).
struct CloudPlacement {
    float offset[3] = {0, 0, 0};
    float scale = 1;
    uint64_t seed = 0;
    bool haze = true;
};

std::vector<CloudPlacement> placements(const CloudParams& params) {
    if (params.clouds <= 1) {
        CloudPlacement one;
        one.seed = params.seed;
        return {one};
    }
    // A jittered k x k lattice in x and z, at random heights.
    const int k = int(std::ceil(std::sqrt(float(params.clouds))));
    const float cell = 1.0f / float(k), scale = 0.85f * cell;
    Pcg32 rng(params.seed, 11);
    std::vector<CloudPlacement> out;
    for (int i = 0; i < params.clouds; ++i) {
        CloudPlacement c;
        c.scale = scale;
        c.offset[0] = float(i % k) * cell + rng.nextFloat() * (cell - scale);
        c.offset[1] = 0.05f + (0.95f - 2 * scale) * rng.nextFloat();
        c.offset[2] = float(i / k) * cell + rng.nextFloat() * (cell - scale);
        c.seed = params.seed + 1000 * uint64_t(i + 1);
        c.haze = false;
        out.push_back(c);
    }
    return out;
}

// One cloud's density at a point of the grid's unit box.
float cloudDensityAt(const CloudParams& params, const CloudPlacement& c, float x, float y,
                     float z) {
    const float lx = (x - c.offset[0]) / c.scale, ly = (y - c.offset[1]) / c.scale,
                lz = (z - c.offset[2]) / c.scale;
    // Flat base: fade out below a third of the height.
    const float base = clampValue((ly - kBase) / kBaseFade, 0.0f, 1.0f);
    if (base == 0.0f) return 0.0f;
    const float px = lx * kExtent[0], py = ly * kExtent[1], pz = lz * kExtent[2];
    float shape = puffShape(px, py, pz);
    if (c.haze)
        shape = std::max(shape, 0.0f);
    else if (!(shape > -0.5f * params.coverage))
        return 0.0f;  // the noise cannot reach
    const float noise = fbm(px * 4.0f, py * 4.0f, pz * 4.0f, params.octaves, c.seed);
    const float density = (shape + params.coverage * (noise - 0.5f)) * base;
    return clampValue(density * 3.0f, 0.0f, 1.0f);
}

float cloudDensityAt(const CloudParams& params, const std::vector<CloudPlacement>& clouds,
                     const int res[3], int i, int j, int k) {
    const float x = (float(i) + 0.5f) / float(res[0]), y = (float(j) + 0.5f) / float(res[1]),
                z = (float(k) + 0.5f) / float(res[2]);
    float v = 0;
    for (const CloudPlacement& c : clouds) v = std::max(v, cloudDensityAt(params, c, x, y, z));
    return v;
}

// Whether cloud `c` can be non-zero anywhere in the box [lo, hi] of the grid's unit box.
bool cloudMayReach(const CloudParams& params, const CloudPlacement& c, const float lo[3],
                   const float hi[3]) {
    // Below the base everything is zero.
    if ((hi[1] - c.offset[1]) / c.scale <= kBase) return false;
    if (c.haze) return true;
    // The noise term is at most coverage / 2 (fbm < 1), so a voxel is non-zero only where
    // the shape exceeds -coverage / 2. The shape falls by at most 1 / (2 r) per unit of
    // (stretched) distance, so the box's centre bounds the shape in all of it.
    float centre[3], halfDiagonal = 0;
    for (int a = 0; a < 3; ++a) {
        centre[a] = (0.5f * (lo[a] + hi[a]) - c.offset[a]) / c.scale * kExtent[a];
        const float half = 0.5f * (hi[a] - lo[a]) / c.scale * kExtent[a] * (a == 1 ? kYStretch : 1);
        halfDiagonal += half * half;
    }
    float smallestRadius = kInfinity;
    for (const Puff& p : kPuffs) smallestRadius = std::min(smallestRadius, p.r);
    const float reach = puffShape(centre[0], centre[1], centre[2]) +
                        std::sqrt(halfDiagonal) / (2.0f * smallestRadius);
    return reach > -0.5f * params.coverage;
}

}  // namespace

void cloudResolution(const CloudParams& params, int res[3]) {
    res[0] = std::max(8, params.resolution);
    res[1] = std::max(4, res[0] / 2);
    res[2] = std::max(6, int(float(res[0]) * 0.7f));
}

DenseGrid makeCloudDensity(const CloudParams& params) {
    int res[3];
    cloudResolution(params, res);
    const std::vector<CloudPlacement> clouds = placements(params);
    std::vector<float> data(size_t(res[0]) * res[1] * res[2]);
    for (int k = 0; k < res[2]; ++k)
        for (int j = 0; j < res[1]; ++j)
            for (int i = 0; i < res[0]; ++i)
                data[(size_t(k) * res[1] + j) * res[0] + i] =
                    cloudDensityAt(params, clouds, res, i, j, k);
    return DenseGrid(res[0], res[1], res[2], 1, std::move(data));
}

bool makeCloudBrick(const CloudParams& params, int bx, int by, int bz, float* values) {
    constexpr int kBrick = 8;
    int res[3];
    cloudResolution(params, res);
    const int b[3] = {bx, by, bz};
    float lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        const int first = b[a] * kBrick, last = std::min(first + kBrick, res[a]) - 1;
        if (first >= res[a]) return false;
        lo[a] = (float(first) + 0.5f) / float(res[a]);
        hi[a] = (float(last) + 0.5f) / float(res[a]);
    }
    std::vector<CloudPlacement> near;
    for (const CloudPlacement& c : placements(params))
        if (cloudMayReach(params, c, lo, hi)) near.push_back(c);
    if (near.empty()) return false;
    bool any = false;
    for (int z = 0; z < kBrick; ++z)
        for (int y = 0; y < kBrick; ++y)
            for (int x = 0; x < kBrick; ++x) {
                const int i = bx * kBrick + x, j = by * kBrick + y, k = bz * kBrick + z;
                float v = 0;
                if (i < res[0] && j < res[1] && k < res[2])
                    v = cloudDensityAt(params, near, res, i, j, k);
                values[(z * kBrick + y) * kBrick + x] = v;
                any |= v != 0.0f;
            }
    return any;
}

}  // namespace ears
