// Two-level majorants of a SparseGrid, following its layout: one bound per brick
// (8 voxels) and one per block (16 bricks = 128 voxels). Each brick cell bounds every value
// the trilinear (or nearest) filter can produce inside it: the extrema of the voxels its
// lookups read plus one voxel of slack against rounding in the world-to-index map, i.e.
// voxels [8b - 1, 8b + 9] per axis. A block's bound is the extreme of its bricks'.
//
// MajorantIterator::hierarchical walks the blocks with a DDA and descends into a block only
// when its majorant is non-zero, so a run of empty blocks costs one segment. Storage
// follows the occupied blocks: 32 KiB per block holding data, 8 bytes per empty one.
#pragma once

#include <cstdint>
#include <vector>

#include "media/sparse_grid.h"

namespace ears {

class HierarchicalMajorants {
public:
    static constexpr int kBrick = SparseGrid::kBrick;  // voxels per brick cell
    static constexpr int kBlock = SparseGrid::kBlock;  // brick cells per block
    static constexpr int kBlockLog2 = SparseGrid::kBlockLog2;

    HierarchicalMajorants() = default;
    explicit HierarchicalMajorants(const SparseGrid& grid);

    // Brick cells and blocks per axis.
    int bricks(int axis) const { return bricks_[axis]; }
    int blocks(int axis) const { return blocks_[axis]; }
    float blockMax(int x, int y, int z) const { return blockMax_[blockIndex(x, y, z)]; }
    float blockMin(int x, int y, int z) const { return blockMin_[blockIndex(x, y, z)]; }
    // Bounds of brick cell (x, y, z); 0 for cells of empty blocks.
    float brickMax(int x, int y, int z) const { return cell(x, y, z)[0]; }
    float brickMin(int x, int y, int z) const { return cell(x, y, z)[1]; }
    size_t memoryBytes() const {
        return (blockMax_.size() + blockMin_.size() + cells_.size()) * sizeof(float) +
               blockTable_.size() * sizeof(uint32_t);
    }

private:
    size_t blockIndex(int x, int y, int z) const {
        return (size_t(z) * blocks_[1] + size_t(y)) * blocks_[0] + size_t(x);
    }
    // Position of brick cell (x, y, z)'s (max, min) pair in cells_.
    size_t cellOffset(int x, int y, int z) const {
        const size_t block = blockIndex(x >> kBlockLog2, y >> kBlockLog2, z >> kBlockLog2);
        const size_t slot =
            size_t((((z & (kBlock - 1)) << kBlockLog2 | (y & (kBlock - 1))) << kBlockLog2) |
                   (x & (kBlock - 1)));
        return (size_t(blockTable_[block]) + slot) * 2;
    }
    const float* cell(int x, int y, int z) const { return cells_.data() + cellOffset(x, y, z); }

    int bricks_[3] = {0, 0, 0}, blocks_[3] = {0, 0, 0};
    std::vector<float> blockMax_, blockMin_;
    // Per block: offset (in cells) of its table in cells_; 0 is the shared all-zero table.
    std::vector<uint32_t> blockTable_;
    std::vector<float> cells_;  // (max, min) per brick cell, block by block
};

}  // namespace ears
