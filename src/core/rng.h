// PCG32 random number generator (O'Neill 2014, pcg-random.org, "XSH RR" variant).
#pragma once

#include <cstdint>

#include "core/math.h"
#include "core/vec.h"

namespace ears {

class Pcg32 {
public:
    Pcg32() { seed(0x853c49e6748fea9bULL, 0xda3e39cb94b95bdbULL); }
    Pcg32(uint64_t initState, uint64_t sequence) { seed(initState, sequence); }

    void seed(uint64_t initState, uint64_t sequence) {
        state_ = 0u;
        inc_ = (sequence << 1u) | 1u;
        nextUint();
        state_ += initState;
        nextUint();
    }

    uint32_t nextUint() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
    }

    // Uniform float in [0, 1): 23 random mantissa bits.
    float nextFloat() {
        const float v = static_cast<float>(nextUint() >> 8) * 0x1p-24f;
        return v < kOneMinusEpsilon ? v : kOneMinusEpsilon;
    }
    double nextDouble() {
        const uint64_t hi = nextUint();
        const uint64_t lo = nextUint();
        return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1p-53;
    }
    Vec2 next2D() {
        const float a = nextFloat();
        return {a, nextFloat()};
    }

private:
    uint64_t state_ = 0;
    uint64_t inc_ = 0;
};

// Stateless 64-bit mix (SplitMix64 finalizer): derives independent per-pixel seeds so that
// an image does not depend on which thread rendered which tile.
inline uint64_t mixBits(uint64_t v) {
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef4bc2dd44dULL;
    v ^= v >> 33;
    return v;
}

// The generator of sample `index` in a family of independent samples named by `key` (a
// pixel's samples, say). PCG32 generators that share their initial state and differ only in
// the stream selector are not independent: with the state fixed per pixel and the sample
// index as the stream, draws of samples 2, 8 or 16 apart correlate (by up to 0.2 over 20,000
// pixels; docs/performance.md, "The pixel estimate in media"). Hashing both state and stream
// from (key, index) removes that; tests/core/rng_test.cpp checks both.
inline Pcg32 independentSampleRng(uint64_t key, uint64_t index) {
    const uint64_t indexHash = mixBits(index + 0x9e3779b97f4a7c15ULL);
    return Pcg32(mixBits(key ^ indexHash), mixBits(key + 0xd1b54a32d192ed03ULL) ^ indexHash);
}

// The generator of camera sample `sampleIndex` of pixel `pixelId` (y * film width + x) in a
// render with `seed`: it depends on nothing else, never on the thread or the tile order.
inline Pcg32 cameraSampleRng(uint64_t seed, uint64_t pixelId, uint64_t sampleIndex) {
    return independentSampleRng(mixBits(seed * 0x9e3779b97f4a7c15ULL + pixelId), sampleIndex);
}

}  // namespace ears
