// A sparse single-channel voxel grid: 8^3-voxel bricks (the size of an OpenVDB leaf node)
// in one pool, found through a two-level table (blocks of 16^3 bricks, i.e. 128^3 voxels,
// the size of an OpenVDB lower internal node). Memory follows the occupied bricks; the
// bounding box costs one 32-bit entry per 128^3 voxels plus 16 KiB per occupied block.
//
// Each brick stores 9^3 values: its own 8^3 voxels and, on its upper faces, a copy of the
// first voxels of the next bricks (an apron). Every trilinear lookup then reads one brick,
// with no branch on brick boundaries. Missing bricks and blocks resolve to a shared zero
// brick through index 0 of each table, so a lookup never branches on occupancy either.
//
// Index convention as DenseGrid: voxel centres at integer coordinates, lookups clamped to
// the edge voxels. Read-only after construction: thread-safe without per-thread state.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/math.h"
#include "core/vec.h"
#include "media/dense_grid.h"

namespace ears {

class SparseGrid {
public:
    static constexpr int kBrickLog2 = 3;
    static constexpr int kBrick = 1 << kBrickLog2;  // voxels per brick edge
    static constexpr int kStride = kBrick + 1;      // stored values per brick edge
    static constexpr int kBrickValues = kStride * kStride * kStride;
    static constexpr int kBlockLog2 = 4;
    static constexpr int kBlock = 1 << kBlockLog2;  // bricks per block edge
    static constexpr int kBlockBricks = kBlock * kBlock * kBlock;

    struct BrickCoord {
        int x, y, z;
    };
    // Writes the 8^3 voxels of brick `b` (x fastest) into `core`; voxels outside the grid
    // must be 0. Called concurrently for different bricks.
    using BrickFill = std::function<void(const BrickCoord& b, float* core)>;

    // The zero grid of one voxel.
    SparseGrid();
    // A grid of nx x ny x nz voxels whose non-zero voxels all lie in `bricks` (each brick
    // listed at most once is not required; duplicates are merged). Throws
    // std::invalid_argument on bad sizes, bricks outside the grid, or a grid whose block
    // table would not fit 32-bit offsets.
    SparseGrid(int nx, int ny, int nz, std::vector<BrickCoord> bricks, const BrickFill& fill);
    // The same voxels as channel 0 of a dense grid (for tests and comparisons).
    static SparseGrid fromDense(const DenseGrid& dense);

    int res(int axis) const { return res_[axis]; }
    // The part of the index space the grid's data fills, [windowLo, windowHi] per axis:
    // the whole grid unless set. A field places this box in the world (a loaded VDB's
    // bricks start on a multiple of 8, its data box need not).
    void setWindow(const int lo[3], const int hi[3]);
    int windowLo(int axis) const { return windowLo_[axis]; }
    int windowHi(int axis) const { return windowHi_[axis]; }
    int bricks(int axis) const { return bricks_[axis]; }
    // Bricks with storage (the listed ones and the neighbours their aprons need).
    size_t storedBricks() const { return pool_.size() / kBrickValues - 1; }
    // Non-zero voxels.
    size_t nonZeroVoxels() const { return nonZero_; }
    size_t memoryBytes() const {
        return pool_.size() * sizeof(float) +
               (blockTable_.size() + brickTable_.size()) * sizeof(uint32_t);
    }
    float maxValue() const { return max_; }
    float minValue() const { return min_; }

    // Whether brick `b` has storage (its values may be non-zero).
    bool hasBrick(int bx, int by, int bz) const { return brickIndex(bx, by, bz) != 0; }
    // Blocks of kBlock^3 bricks per axis, and whether a block holds any brick with storage
    // (one read: what lets a scan over a mostly empty grid skip its empty blocks).
    int blocks(int axis) const { return blocks_[axis]; }
    bool hasBlock(int x, int y, int z) const {
        return blockTable_[(size_t(z) * blocks_[1] + size_t(y)) * blocks_[0] + size_t(x)] != 0;
    }

    float voxel(int x, int y, int z) const {
        const float* b = brickValues(x >> kBrickLog2, y >> kBrickLog2, z >> kBrickLog2);
        return b[local(x & (kBrick - 1), y & (kBrick - 1), z & (kBrick - 1))];
    }
    // Trilinear interpolation at continuous index coordinates, clamped to the edge voxels;
    // the same arithmetic as DenseGrid::lookup, so both give the same value bit for bit.
    EARS_ALWAYS_INLINE float lookup(const Vec3& index) const {
        int i0[3];
        float w[3];
        for (int a = 0; a < 3; ++a) {
            const float p = clampValue(index[a], 0.0f, float(res_[a] - 1));
            const float f = std::floor(p);
            i0[a] = int(f);
            w[a] = p - f;
        }
        const float* c =
            brickValues(i0[0] >> kBrickLog2, i0[1] >> kBrickLog2, i0[2] >> kBrickLog2) +
            local(i0[0] & (kBrick - 1), i0[1] & (kBrick - 1), i0[2] & (kBrick - 1));
        // At the last voxel of an axis the apron holds 0, weighted by w = 0.
        const auto lerp = [](float a, float b, float t) { return a * (1 - t) + b * t; };
        constexpr int dy = kStride, dz = kStride * kStride;
        const float c00 = lerp(c[0], c[1], w[0]), c10 = lerp(c[dy], c[dy + 1], w[0]);
        const float c01 = lerp(c[dz], c[dz + 1], w[0]);
        const float c11 = lerp(c[dz + dy], c[dz + dy + 1], w[0]);
        return lerp(lerp(c00, c10, w[1]), lerp(c01, c11, w[1]), w[2]);
    }
    float lookupNearest(const Vec3& index) const {
        int v[3];
        for (int a = 0; a < 3; ++a)
            v[a] = std::min(int(std::floor(clampValue(index[a], 0.0f, float(res_[a] - 1)) + 0.5f)),
                            res_[a] - 1);
        return voxel(v[0], v[1], v[2]);
    }

    // The stored values of every brick, for validation (clampSmallNegatives).
    std::vector<float>& mutablePool() { return pool_; }
    // Recomputes the extrema after the pool was changed.
    void updateExtrema();

private:
    static int local(int x, int y, int z) { return (z * kStride + y) * kStride + x; }
    uint32_t brickIndex(int bx, int by, int bz) const {
        const size_t block =
            (size_t(bz >> kBlockLog2) * blocks_[1] + size_t(by >> kBlockLog2)) * blocks_[0] +
            size_t(bx >> kBlockLog2);
        const uint32_t slot =
            uint32_t((((bz & (kBlock - 1)) << kBlockLog2 | (by & (kBlock - 1))) << kBlockLog2) |
                     (bx & (kBlock - 1)));
        return brickTable_[size_t(blockTable_[block]) + slot];
    }
    const float* brickValues(int bx, int by, int bz) const {
        return pool_.data() + size_t(brickIndex(bx, by, bz)) * kBrickValues;
    }

    int res_[3] = {1, 1, 1}, bricks_[3] = {1, 1, 1}, blocks_[3] = {1, 1, 1};
    int windowLo_[3] = {0, 0, 0}, windowHi_[3] = {0, 0, 0};
    // Per block: the offset of its brick table in brickTable_ (0: the all-empty table).
    std::vector<uint32_t> blockTable_;
    // Per block slot: the brick's index in the pool (0: the zero brick).
    std::vector<uint32_t> brickTable_;
    std::vector<float> pool_;
    size_t nonZero_ = 0;
    float max_ = 0, min_ = 0;
};

}  // namespace ears
