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

}  // namespace

DenseGrid makeCloudDensity(const CloudParams& params) {
    const int nx = std::max(8, params.resolution);
    const int ny = std::max(4, nx / 2), nz = std::max(6, int(float(nx) * 0.7f));
    // Puffs in unit-box coordinates (x, y, z in [0,1]), radius relative to the box.
    struct Puff {
        float x, y, z, r;
    };
    const Puff puffs[] = {{0.5f, 0.42f, 0.5f, 0.30f},
                          {0.30f, 0.38f, 0.45f, 0.22f},
                          {0.70f, 0.40f, 0.55f, 0.24f},
                          {0.45f, 0.62f, 0.5f, 0.20f},
                          {0.60f, 0.58f, 0.42f, 0.17f}};
    std::vector<float> data(size_t(nx) * ny * nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const float x = (float(i) + 0.5f) / float(nx), y = (float(j) + 0.5f) / float(ny),
                            z = (float(k) + 0.5f) / float(nz);
                // World-proportional coordinates so puffs are round.
                const float px = x * 2.0f, py = y * 1.0f, pz = z * 1.4f;
                float shape = 0;
                for (const Puff& p : puffs) {
                    const float dx = px - p.x * 2.0f, dy = (py - p.y) * 1.3f, dz = pz - p.z * 1.4f;
                    const float d = std::sqrt(dx * dx + dy * dy + dz * dz) / (p.r * 2.0f);
                    shape = std::max(shape, 1.0f - d);
                }
                // Flat base: fade out below a third of the height.
                const float base = clampValue((y - 0.18f) / 0.12f, 0.0f, 1.0f);
                const float noise =
                    fbm(px * 4.0f, py * 4.0f, pz * 4.0f, params.octaves, params.seed);
                const float density = (shape + params.coverage * (noise - 0.5f)) * base;
                data[(size_t(k) * ny + j) * nx + i] = clampValue(density * 3.0f, 0.0f, 1.0f);
            }
    return DenseGrid(nx, ny, nz, 1, std::move(data));
}

}  // namespace ears
