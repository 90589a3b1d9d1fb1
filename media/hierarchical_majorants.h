// Two-level majorants of a SparseGrid: one bound per cell of 4 or 8 voxels and one per
// block of 128 voxels (the grid's blocks). A trilinear (or nearest) lookup at a point of a
// cell of s voxels reads only the voxels [s c, s c + s] per axis (its support). A point the
// walk places in the cell can land in the index space slightly outside it, by the rounding
// of the world-to-index map; it then gives weight at most 3 e to the voxels one step beyond
// the support, for a rounding error of e voxels. Each cell therefore keeps the maximum over
// its support and, apart, how far the maximum over the support plus one voxel on each side
// exceeds it; a walk adds `slack` times that excess, slack = min(1, 3 e) for the error bound
// of its own ray (IndexRounding), which for ordinary scenes is a few thousandths of a voxel.
// (pbrt-v4 bounds with the whole extra voxel, which in a cloud measured about a quarter more
// null collisions; slack 1 reproduces it.) The minimum, which no walk needs tight, is the
// one over the support plus the extra voxel. A block's bound is the extreme of its cells'
// with the whole excess.
//
// MajorantIterator::hierarchical walks the blocks with a DDA and descends into a block only
// when its majorant is non-zero, so a run of empty blocks costs one segment. Storage
// follows the occupied blocks: 384 KiB (4-voxel cells) or 48 KiB (8-voxel cells) per block
// near data, 12 bytes per empty one. Cells of 4 voxels (tighter bounds, fewer null
// collisions) are used while their tables stay within 24 MiB (64 blocks near data), 8-voxel
// cells beyond (large grids, where the tables' cache misses cost more). Within that limit
// HeterogeneousMedium may still take 8-voxel cells, where its walks are measured to be
// cheaper with them (media/majorant_walk_cost.h).
#pragma once

#include <cstdint>
#include <vector>

#include "media/sparse_grid.h"

namespace ears {

// total - base, rounded up so that base + excess >= total in float.
float roundedUpExcess(float base, float total);

class HierarchicalMajorants {
public:
    static constexpr int kBlockVoxelsLog2 = SparseGrid::kBrickLog2 + SparseGrid::kBlockLog2;

    HierarchicalMajorants() = default;
    // `cellVoxelsLog2`: 2 or 3 (cells of 4 or 8 voxels); -1 chooses (see above).
    explicit HierarchicalMajorants(const SparseGrid& grid, int cellVoxelsLog2 = -1);

    // Voxels per cell edge, cells per block edge.
    int cellVoxels() const { return 1 << cellLog2_; }
    int blockCells() const { return 1 << blockLog2_; }
    // Cells and blocks per axis.
    int cells(int axis) const { return cells_[axis]; }
    int blocks(int axis) const { return blocks_[axis]; }
    float blockMax(int x, int y, int z) const { return blockMax_[blockIndex(x, y, z)]; }
    float blockMin(int x, int y, int z) const { return blockMin_[blockIndex(x, y, z)]; }
    // Bounds of cell (x, y, z); 0 for cells of empty blocks. cellMax is the maximum over the
    // support, cellMaxExcess what the extra voxel on each side adds to it.
    float cellMax(int x, int y, int z) const { return cell(x, y, z)[0]; }
    float cellMaxExcess(int x, int y, int z) const { return cell(x, y, z)[1]; }
    float cellMin(int x, int y, int z) const { return cell(x, y, z)[2]; }
    // All three: {max, excess, min}.
    const float* cellBounds(int x, int y, int z) const { return cell(x, y, z); }
    static constexpr int kValuesPerCell = 3;
    size_t memoryBytes() const {
        return (blockMax_.size() + blockMin_.size() + values_.size()) * sizeof(float) +
               blockTable_.size() * sizeof(uint32_t);
    }

private:
    size_t blockIndex(int x, int y, int z) const {
        return (size_t(z) * blocks_[1] + size_t(y)) * blocks_[0] + size_t(x);
    }
    // Position of cell (x, y, z)'s bounds in values_.
    size_t cellOffset(int x, int y, int z) const {
        const int mask = (1 << blockLog2_) - 1;
        const size_t block = blockIndex(x >> blockLog2_, y >> blockLog2_, z >> blockLog2_);
        const size_t slot =
            size_t((((z & mask) << blockLog2_ | (y & mask)) << blockLog2_) | (x & mask));
        return (size_t(blockTable_[block]) + slot) * kValuesPerCell;
    }
    const float* cell(int x, int y, int z) const { return values_.data() + cellOffset(x, y, z); }

    int cellLog2_ = SparseGrid::kBrickLog2, blockLog2_ = SparseGrid::kBlockLog2;
    int cells_[3] = {0, 0, 0}, blocks_[3] = {0, 0, 0};
    std::vector<float> blockMax_, blockMin_;
    // Per block: offset (in cells) of its table in values_; 0 is the shared all-zero table.
    std::vector<uint32_t> blockTable_;
    std::vector<float> values_;  // (max, excess, min) per cell, block by block
};

}  // namespace ears
