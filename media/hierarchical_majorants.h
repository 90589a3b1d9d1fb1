// Two-level majorants of a SparseGrid: one bound per cell of 4 or 8 voxels and one per
// block of 128 voxels (the grid's blocks). Each cell bounds every value the trilinear (or
// nearest) filter can produce inside it: the extrema of the voxels its lookups read plus
// one voxel of slack against rounding in the world-to-index map, i.e. voxels
// [s c - 1, s c + s + 1] per axis for cells of s voxels. A block's bound is the extreme of
// its cells'.
//
// MajorantIterator::hierarchical walks the blocks with a DDA and descends into a block only
// when its majorant is non-zero, so a run of empty blocks costs one segment. Storage
// follows the occupied blocks: 256 KiB (4-voxel cells) or 32 KiB (8-voxel cells) per block
// near data, 12 bytes per empty one. Cells of 4 voxels (tighter bounds, fewer null
// collisions) are used while their tables stay within 16 MiB (64 blocks near data), 8-voxel
// cells beyond (large grids, where the tables' cache misses cost more).
#pragma once

#include <cstdint>
#include <vector>

#include "media/sparse_grid.h"

namespace ears {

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
    // Bounds of cell (x, y, z); 0 for cells of empty blocks.
    float cellMax(int x, int y, int z) const { return cell(x, y, z)[0]; }
    float cellMin(int x, int y, int z) const { return cell(x, y, z)[1]; }
    // Both: {max, min}.
    const float* cellBounds(int x, int y, int z) const { return cell(x, y, z); }
    size_t memoryBytes() const {
        return (blockMax_.size() + blockMin_.size() + values_.size()) * sizeof(float) +
               blockTable_.size() * sizeof(uint32_t);
    }

private:
    size_t blockIndex(int x, int y, int z) const {
        return (size_t(z) * blocks_[1] + size_t(y)) * blocks_[0] + size_t(x);
    }
    // Position of cell (x, y, z)'s (max, min) pair in values_.
    size_t cellOffset(int x, int y, int z) const {
        const int mask = (1 << blockLog2_) - 1;
        const size_t block = blockIndex(x >> blockLog2_, y >> blockLog2_, z >> blockLog2_);
        const size_t slot =
            size_t((((z & mask) << blockLog2_ | (y & mask)) << blockLog2_) | (x & mask));
        return (size_t(blockTable_[block]) + slot) * 2;
    }
    const float* cell(int x, int y, int z) const { return values_.data() + cellOffset(x, y, z); }

    int cellLog2_ = SparseGrid::kBrickLog2, blockLog2_ = SparseGrid::kBlockLog2;
    int cells_[3] = {0, 0, 0}, blocks_[3] = {0, 0, 0};
    std::vector<float> blockMax_, blockMin_;
    // Per block: offset (in cells) of its table in values_; 0 is the shared all-zero table.
    std::vector<uint32_t> blockTable_;
    std::vector<float> values_;  // (max, min) per cell, block by block
};

}  // namespace ears
