#include "media/sparse_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace ears {

namespace {

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

}  // namespace

SparseGrid::SparseGrid()
    : blockTable_(1, 0), brickTable_(kBlockBricks, 0), pool_(kBrickValues, 0.0f) {}

SparseGrid::SparseGrid(int nx, int ny, int nz, std::vector<BrickCoord> bricks,
                       const BrickFill& fill) {
    if (nx <= 0 || ny <= 0 || nz <= 0) throw std::invalid_argument("grid resolution must be > 0");
    res_[0] = nx, res_[1] = ny, res_[2] = nz;
    for (int a = 0; a < 3; ++a) {
        windowHi_[a] = res_[a] - 1;
        bricks_[a] = ceilDiv(res_[a], kBrick);
        blocks_[a] = ceilDiv(bricks_[a], kBlock);
    }
    const uint64_t blockCount = uint64_t(blocks_[0]) * blocks_[1] * blocks_[2];
    // 2^24 blocks is a box of 32768^3 voxels; the table alone would then take 64 MiB.
    if (blockCount > (uint64_t(1) << 24))
        throw std::invalid_argument("sparse grid of " + std::to_string(nx) + "x" +
                                    std::to_string(ny) + "x" + std::to_string(nz) +
                                    " voxels spans too large a bounding box");
    const auto key = [&](int x, int y, int z) {
        return (uint64_t(z) * uint64_t(bricks_[1]) + uint64_t(y)) * uint64_t(bricks_[0]) +
               uint64_t(x);
    };
    const auto coordOf = [&](uint64_t k) {
        BrickCoord b;
        b.x = int(k % uint64_t(bricks_[0]));
        k /= uint64_t(bricks_[0]);
        b.y = int(k % uint64_t(bricks_[1]));
        b.z = int(k / uint64_t(bricks_[1]));
        return b;
    };
    // The listed bricks, and the lower neighbours whose aprons copy their first voxels.
    std::vector<uint64_t> listed, stored;
    listed.reserve(bricks.size());
    stored.reserve(bricks.size() * 8);
    for (const BrickCoord& b : bricks) {
        if (b.x < 0 || b.y < 0 || b.z < 0 || b.x >= bricks_[0] || b.y >= bricks_[1] ||
            b.z >= bricks_[2])
            throw std::invalid_argument("sparse grid brick outside the grid");
        listed.push_back(key(b.x, b.y, b.z));
        for (int e = 0; e < 8; ++e) {
            const int x = b.x - (e & 1), y = b.y - ((e >> 1) & 1), z = b.z - ((e >> 2) & 1);
            if (x >= 0 && y >= 0 && z >= 0) stored.push_back(key(x, y, z));
        }
    }
    bricks.clear();
    bricks.shrink_to_fit();
    std::sort(listed.begin(), listed.end());
    listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
    std::sort(stored.begin(), stored.end());
    stored.erase(std::unique(stored.begin(), stored.end()), stored.end());
    if (stored.size() + 1 >= std::numeric_limits<uint32_t>::max() / kBrickValues)
        throw std::invalid_argument("sparse grid has too many bricks");

    // Tables: block 0 of brickTable_ is the shared all-empty table.
    blockTable_.assign(blockCount, 0);
    brickTable_.assign(kBlockBricks, 0);
    for (size_t i = 0; i < stored.size(); ++i) {
        const BrickCoord b = coordOf(stored[i]);
        const size_t block =
            (size_t(b.z >> kBlockLog2) * blocks_[1] + size_t(b.y >> kBlockLog2)) * blocks_[0] +
            size_t(b.x >> kBlockLog2);
        if (blockTable_[block] == 0) {
            if (brickTable_.size() + kBlockBricks > std::numeric_limits<uint32_t>::max())
                throw std::invalid_argument("sparse grid has too many blocks");
            blockTable_[block] = uint32_t(brickTable_.size());
            brickTable_.resize(brickTable_.size() + kBlockBricks, 0);
        }
        const uint32_t slot =
            uint32_t((((b.z & (kBlock - 1)) << kBlockLog2 | (b.y & (kBlock - 1))) << kBlockLog2) |
                     (b.x & (kBlock - 1)));
        brickTable_[blockTable_[block] + slot] = uint32_t(i + 1);
    }
    pool_.assign((stored.size() + 1) * size_t(kBrickValues), 0.0f);

    // The listed bricks' own voxels (concurrently: each writes only its brick)...
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, listed.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
            float core[kBrick * kBrick * kBrick];
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const BrickCoord b = coordOf(listed[i]);
                std::fill(std::begin(core), std::end(core), 0.0f);
                fill(b, core);
                float* dst = pool_.data() + size_t(brickIndex(b.x, b.y, b.z)) * kBrickValues;
                for (int z = 0; z < kBrick; ++z)
                    for (int y = 0; y < kBrick; ++y)
                        for (int x = 0; x < kBrick; ++x)
                            dst[local(x, y, z)] = core[(z * kBrick + y) * kBrick + x];
            }
        });
    // ... then every stored brick's apron from its upper neighbours' own voxels (read only).
    tbb::parallel_for(tbb::blocked_range<size_t>(0, stored.size(), 64),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                              const BrickCoord b = coordOf(stored[i]);
                              float* dst = pool_.data() + (i + 1) * size_t(kBrickValues);
                              for (int z = 0; z < kStride; ++z)
                                  for (int y = 0; y < kStride; ++y)
                                      for (int x = 0; x < kStride; ++x) {
                                          if (x < kBrick && y < kBrick && z < kBrick) continue;
                                          const int gx = b.x * kBrick + x, gy = b.y * kBrick + y,
                                                    gz = b.z * kBrick + z;
                                          if (gx >= res_[0] || gy >= res_[1] || gz >= res_[2])
                                              continue;
                                          dst[local(x, y, z)] = voxel(gx, gy, gz);
                                      }
                          }
                      });
    updateExtrema();
}

void SparseGrid::setWindow(const int lo[3], const int hi[3]) {
    for (int a = 0; a < 3; ++a)
        if (lo[a] < 0 || hi[a] < lo[a] || hi[a] >= res_[a])
            throw std::invalid_argument("sparse grid window outside the grid");
    for (int a = 0; a < 3; ++a) windowLo_[a] = lo[a], windowHi_[a] = hi[a];
}

void SparseGrid::updateExtrema() {
    max_ = 0;
    min_ = 0;
    nonZero_ = 0;
    // Own voxels only (the aprons repeat them); brick 0 is the zero brick.
    for (size_t b = 1; b * kBrickValues < pool_.size(); ++b) {
        const float* v = pool_.data() + b * kBrickValues;
        for (int z = 0; z < kBrick; ++z)
            for (int y = 0; y < kBrick; ++y)
                for (int x = 0; x < kBrick; ++x) {
                    const float f = v[local(x, y, z)];
                    max_ = std::max(max_, f);
                    min_ = std::min(min_, f);
                    nonZero_ += f != 0.0f;
                }
    }
}

SparseGrid SparseGrid::fromDense(const DenseGrid& dense) {
    const int n[3] = {dense.nx(), dense.ny(), dense.nz()};
    std::vector<BrickCoord> bricks;
    for (int bz = 0; bz < ceilDiv(n[2], kBrick); ++bz)
        for (int by = 0; by < ceilDiv(n[1], kBrick); ++by)
            for (int bx = 0; bx < ceilDiv(n[0], kBrick); ++bx) {
                bool any = false;
                for (int z = bz * kBrick; z < std::min(n[2], (bz + 1) * kBrick) && !any; ++z)
                    for (int y = by * kBrick; y < std::min(n[1], (by + 1) * kBrick) && !any; ++y)
                        for (int x = bx * kBrick; x < std::min(n[0], (bx + 1) * kBrick); ++x)
                            if (dense.voxel(x, y, z).r != 0.0f) {
                                any = true;
                                break;
                            }
                if (any) bricks.push_back({bx, by, bz});
            }
    return SparseGrid(n[0], n[1], n[2], std::move(bricks), [&](const BrickCoord& b, float* core) {
        for (int z = 0; z < kBrick; ++z)
            for (int y = 0; y < kBrick; ++y)
                for (int x = 0; x < kBrick; ++x) {
                    const int gx = b.x * kBrick + x, gy = b.y * kBrick + y, gz = b.z * kBrick + z;
                    if (gx < n[0] && gy < n[1] && gz < n[2])
                        core[(z * kBrick + y) * kBrick + x] = dense.voxel(gx, gy, gz).r;
                }
    });
}

}  // namespace ears
