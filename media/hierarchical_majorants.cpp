#include "media/hierarchical_majorants.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ears {

HierarchicalMajorants::HierarchicalMajorants(const SparseGrid& grid) {
    for (int a = 0; a < 3; ++a) {
        bricks_[a] = grid.bricks(a);
        blocks_[a] = (bricks_[a] + kBlock - 1) / kBlock;
    }
    const size_t blockCount = size_t(blocks_[0]) * blocks_[1] * blocks_[2];
    blockMax_.assign(blockCount, 0.0f);
    blockMin_.assign(blockCount, 0.0f);
    blockTable_.assign(blockCount, 0);
    cells_.assign(size_t(2) * SparseGrid::kBlockBricks, 0.0f);  // the shared zero table

    // Whether any brick within one brick of (x, y, z) has storage: only then can the cell's
    // slack region [8b - 1, 8b + 9] hold a non-zero voxel.
    const auto nearStoredBrick = [&](int x, int y, int z) {
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int bx = x + dx, by = y + dy, bz = z + dz;
                    if (bx >= 0 && by >= 0 && bz >= 0 && bx < bricks_[0] && by < bricks_[1] &&
                        bz < bricks_[2] && grid.hasBrick(bx, by, bz))
                        return true;
                }
        return false;
    };
    const auto blockRange = [&](int block, int axis, int& lo, int& hi) {
        lo = block * kBlock;
        hi = std::min(lo + kBlock, bricks_[axis]);
    };
    // Blocks that need a table: those with a stored brick in or next to them.
    std::vector<size_t> occupied;
    for (int z = 0; z < blocks_[2]; ++z)
        for (int y = 0; y < blocks_[1]; ++y)
            for (int x = 0; x < blocks_[0]; ++x) {
                int lo[3], hi[3];
                blockRange(x, 0, lo[0], hi[0]);
                blockRange(y, 1, lo[1], hi[1]);
                blockRange(z, 2, lo[2], hi[2]);
                bool any = false;
                for (int bz = std::max(lo[2] - 1, 0); bz < std::min(hi[2] + 1, bricks_[2]) && !any;
                     ++bz)
                    for (int by = std::max(lo[1] - 1, 0);
                         by < std::min(hi[1] + 1, bricks_[1]) && !any; ++by)
                        for (int bx = std::max(lo[0] - 1, 0); bx < std::min(hi[0] + 1, bricks_[0]);
                             ++bx)
                            if (grid.hasBrick(bx, by, bz)) {
                                any = true;
                                break;
                            }
                if (!any) continue;
                const size_t b = blockIndex(x, y, z);
                if (cells_.size() / 2 + SparseGrid::kBlockBricks >
                    std::numeric_limits<uint32_t>::max())
                    throw std::invalid_argument("majorant table too large");
                blockTable_[b] = uint32_t(cells_.size() / 2);
                cells_.resize(cells_.size() + size_t(2) * SparseGrid::kBlockBricks, 0.0f);
                occupied.push_back(b);
            }

    const int res[3] = {grid.res(0), grid.res(1), grid.res(2)};
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, occupied.size(), 1),
        [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const size_t b = occupied[i];
                const int block[3] = {int(b % size_t(blocks_[0])),
                                      int(b / size_t(blocks_[0]) % size_t(blocks_[1])),
                                      int(b / (size_t(blocks_[0]) * blocks_[1]))};
                int lo[3], hi[3];
                for (int a = 0; a < 3; ++a) blockRange(block[a], a, lo[a], hi[a]);
                float bMax = 0, bMin = std::numeric_limits<float>::infinity();
                for (int cz = lo[2]; cz < hi[2]; ++cz)
                    for (int cy = lo[1]; cy < hi[1]; ++cy)
                        for (int cx = lo[0]; cx < hi[0]; ++cx) {
                            float mx = 0, mn = 0;
                            if (nearStoredBrick(cx, cy, cz)) {
                                const int c[3] = {cx, cy, cz};
                                int vlo[3], vhi[3];
                                for (int a = 0; a < 3; ++a) {
                                    vlo[a] = std::max(c[a] * kBrick - 1, 0);
                                    vhi[a] = std::min(c[a] * kBrick + kBrick + 1, res[a] - 1);
                                }
                                mx = -std::numeric_limits<float>::infinity();
                                mn = std::numeric_limits<float>::infinity();
                                for (int z = vlo[2]; z <= vhi[2]; ++z)
                                    for (int y = vlo[1]; y <= vhi[1]; ++y)
                                        for (int x = vlo[0]; x <= vhi[0]; ++x) {
                                            const float v = grid.voxel(x, y, z);
                                            mx = std::max(mx, v);
                                            mn = std::min(mn, v);
                                        }
                                mx = std::max(mx, 0.0f);
                                mn = std::max(mn, 0.0f);
                            }
                            float* cellValues = cells_.data() + cellOffset(cx, cy, cz);
                            cellValues[0] = mx;
                            cellValues[1] = mn;
                            bMax = std::max(bMax, mx);
                            bMin = std::min(bMin, mn);
                        }
                blockMax_[b] = bMax;
                blockMin_[b] = bMin;
            }
        });
}

}  // namespace ears
