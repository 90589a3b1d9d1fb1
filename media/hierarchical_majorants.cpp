#include "media/hierarchical_majorants.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ears {

float roundedUpExcess(float base, float total) {
    float excess = total - base;
    // Rounded so that base + excess never falls below total (slack weight 1 must bound).
    while (base + excess < total) excess = std::nextafter(excess, kInfinity);
    return excess;
}

HierarchicalMajorants::HierarchicalMajorants(const SparseGrid& grid, int cellVoxelsLog2) {
    constexpr int kBrick = SparseGrid::kBrick;
    const int res[3] = {grid.res(0), grid.res(1), grid.res(2)};
    for (int a = 0; a < 3; ++a)
        blocks_[a] = (res[a] + (1 << kBlockVoxelsLog2) - 1) >> kBlockVoxelsLog2;
    const size_t blockCount = size_t(blocks_[0]) * blocks_[1] * blocks_[2];

    // Whether any stored brick holds a voxel of the box [lo, hi] (voxels, inclusive).
    const auto storedBrickIn = [&](const int lo[3], const int hi[3]) {
        int bLo[3], bHi[3];
        for (int a = 0; a < 3; ++a) {
            bLo[a] = std::max(lo[a], 0) / kBrick;
            bHi[a] = std::min(hi[a], res[a] - 1) / kBrick;
            if (bLo[a] > bHi[a]) return false;
        }
        for (int bz = bLo[2]; bz <= bHi[2]; ++bz)
            for (int by = bLo[1]; by <= bHi[1]; ++by)
                for (int bx = bLo[0]; bx <= bHi[0]; ++bx)
                    if (grid.hasBrick(bx, by, bz)) return true;
        return false;
    };
    // The grid's blocks are these blocks (kBlockVoxelsLog2 is the brick and block size):
    // a block's slack region reaches one voxel into its neighbours only, so a block whose
    // neighbourhood holds no stored block is skipped at once. Without that, two voxels
    // 30,000 apart meant 13 million blocks scanned brick by brick.
    static_assert(kBlockVoxelsLog2 == SparseGrid::kBrickLog2 + SparseGrid::kBlockLog2);
    const auto neighbourhoodStored = [&](int x, int y, int z) {
        for (int k = std::max(z - 1, 0); k <= std::min(z + 1, grid.blocks(2) - 1); ++k)
            for (int j = std::max(y - 1, 0); j <= std::min(y + 1, grid.blocks(1) - 1); ++j)
                for (int i = std::max(x - 1, 0); i <= std::min(x + 1, grid.blocks(0) - 1); ++i)
                    if (grid.hasBlock(i, j, k)) return true;
        return false;
    };
    // Blocks that need a table: those whose slack region reaches a stored brick.
    std::vector<size_t> occupied;
    for (int z = 0; z < blocks_[2]; ++z)
        for (int y = 0; y < blocks_[1]; ++y)
            for (int x = 0; x < blocks_[0]; ++x) {
                if (!neighbourhoodStored(x, y, z)) continue;
                const int block[3] = {x, y, z};
                int lo[3], hi[3];
                for (int a = 0; a < 3; ++a) {
                    lo[a] = (block[a] << kBlockVoxelsLog2) - 1;
                    hi[a] = ((block[a] + 1) << kBlockVoxelsLog2) + 1;
                }
                if (storedBrickIn(lo, hi)) occupied.push_back(blockIndex(x, y, z));
            }
    if (cellVoxelsLog2 < 0) {
        // 4-voxel cells (tighter bounds, fewer null collisions) while their tables stay
        // small enough to sit in cache; beyond that the walk's cache misses cost more than
        // the null collisions saved, and 8-voxel cells take an eighth of the memory.
        const double fineBytes =
            double(occupied.size()) * double(size_t(kValuesPerCell) << 15) * sizeof(float);
        cellVoxelsLog2 = fineBytes <= 24.0 * (1 << 20) ? 2 : 3;
    }
    if (cellVoxelsLog2 < 2 || cellVoxelsLog2 > 3)
        throw std::invalid_argument("majorant cells must be 4 or 8 voxels");
    cellLog2_ = cellVoxelsLog2;
    blockLog2_ = kBlockVoxelsLog2 - cellLog2_;
    const int cellVoxelCount = 1 << cellLog2_;
    const size_t cellsPerBlock = size_t(1) << (3 * blockLog2_);
    for (int a = 0; a < 3; ++a) cells_[a] = (res[a] + cellVoxelCount - 1) >> cellLog2_;

    blockMax_.assign(blockCount, 0.0f);
    blockMin_.assign(blockCount, 0.0f);
    blockTable_.assign(blockCount, 0);
    values_.assign(kValuesPerCell * cellsPerBlock, 0.0f);  // the shared zero table
    for (const size_t b : occupied) {
        if (values_.size() / kValuesPerCell + cellsPerBlock > std::numeric_limits<uint32_t>::max())
            throw std::invalid_argument("majorant table too large");
        blockTable_[b] = uint32_t(values_.size() / kValuesPerCell);
        values_.resize(values_.size() + kValuesPerCell * cellsPerBlock, 0.0f);
    }

    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, occupied.size(), 1),
        [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const size_t b = occupied[i];
                const int block[3] = {int(b % size_t(blocks_[0])),
                                      int(b / size_t(blocks_[0]) % size_t(blocks_[1])),
                                      int(b / (size_t(blocks_[0]) * blocks_[1]))};
                int cLo[3], cHi[3];
                for (int a = 0; a < 3; ++a) {
                    cLo[a] = block[a] << blockLog2_;
                    cHi[a] = std::min(cLo[a] + (1 << blockLog2_), cells_[a]);
                }
                float bMax = 0, bMin = std::numeric_limits<float>::infinity();
                for (int cz = cLo[2]; cz < cHi[2]; ++cz)
                    for (int cy = cLo[1]; cy < cHi[1]; ++cy)
                        for (int cx = cLo[0]; cx < cHi[0]; ++cx) {
                            const int c[3] = {cx, cy, cz};
                            // The support, and one voxel beyond it.
                            int sLo[3], sHi[3], lo[3], hi[3];
                            for (int a = 0; a < 3; ++a) {
                                sLo[a] = c[a] * cellVoxelCount;
                                sHi[a] = c[a] * cellVoxelCount + cellVoxelCount;
                                lo[a] = sLo[a] - 1;
                                hi[a] = sHi[a] + 1;
                            }
                            float mxSupport = 0, mx = 0, mn = 0;
                            if (storedBrickIn(lo, hi)) {
                                for (int a = 0; a < 3; ++a) {
                                    lo[a] = std::max(lo[a], 0);
                                    hi[a] = std::min(hi[a], res[a] - 1);
                                    // Lookups clamp to the edge voxels.
                                    sLo[a] = std::clamp(sLo[a], 0, res[a] - 1);
                                    sHi[a] = std::clamp(sHi[a], 0, res[a] - 1);
                                }
                                mx = -std::numeric_limits<float>::infinity();
                                mn = std::numeric_limits<float>::infinity();
                                mxSupport = mx;
                                for (int z = lo[2]; z <= hi[2]; ++z)
                                    for (int y = lo[1]; y <= hi[1]; ++y)
                                        for (int x = lo[0]; x <= hi[0]; ++x) {
                                            const float v = grid.voxel(x, y, z);
                                            mx = std::max(mx, v);
                                            mn = std::min(mn, v);
                                            if (x >= sLo[0] && x <= sHi[0] && y >= sLo[1] &&
                                                y <= sHi[1] && z >= sLo[2] && z <= sHi[2])
                                                mxSupport = std::max(mxSupport, v);
                                        }
                                mx = std::max(mx, 0.0f);
                                mn = std::max(mn, 0.0f);
                                mxSupport = std::max(mxSupport, 0.0f);
                            }
                            float* values = values_.data() + cellOffset(cx, cy, cz);
                            values[0] = mxSupport;
                            values[1] = roundedUpExcess(mxSupport, mx);
                            values[2] = mn;
                            bMax = std::max(bMax, mx);
                            bMin = std::min(bMin, mn);
                        }
                blockMax_[b] = bMax;
                blockMin_[b] = bMin;
            }
        });
}

}  // namespace ears
