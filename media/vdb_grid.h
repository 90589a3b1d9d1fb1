// OpenVDB FloatGrid loading. The tree's leaves are copied into a SparseGrid (one brick per
// 8^3 leaf; memory follows the active voxels, not the bounding box), so lookups need no
// OpenVDB accessors (thread-safe, no per-thread state) and OpenVDB's headers stay in
// vdb_grid.cpp.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/transform.h"
#include "core/vec.h"
#include "media/dense_grid.h"
#include "media/sparse_grid.h"

namespace ears {

struct VdbGrid {
    std::shared_ptr<const SparseGrid> grid;  // node-centred samples
    Transform unitToWorld;                   // unit cube of `grid` -> the VDB's world space
    float voxelSize = 0;                     // the largest voxel edge in the VDB's world space
    size_t activeVoxels = 0;                 // as OpenVDB counts them
};

// Active tiles of a grid are stored as voxels: 2^30 of them take 4 GiB, and more are
// refused rather than exhausting the machine's memory.
inline constexpr uint64_t kMaxActiveTileVoxels = uint64_t(1) << 30;

// Loads the FloatGrid `gridName` from `path`. Throws InputError naming the file when it is
// missing or unreadable, has no grid of that name (listing the grids it has), the grid is
// not a float grid, its transform is not affine, its active voxels span too large a box
// to index (beyond 32768^3 voxels), its active tiles cover more than kMaxActiveTileVoxels,
// or it holds negative values (level sets are not densities).
// `maxActiveTileVoxels` lowers the bound (the fuzz target's, so that its inputs stay
// small and fast).
VdbGrid loadVdbGrid(const std::string& path, const std::string& gridName = "density",
                    uint64_t maxActiveTileVoxels = kMaxActiveTileVoxels);

// Writes channel 0 of `grid` as an OpenVDB FloatGrid named `gridName` (only non-zero voxels
// are stored), voxel (i, j, k) centred at origin + voxelSize * (i, j, k). For generated
// scenes and tests that must not include OpenVDB themselves. Throws InputError on I/O
// failure.
void writeVdbGrid(const std::string& path, const DenseGrid& grid, float voxelSize,
                  const Vec3& origin, const std::string& gridName = "density");

// Writes a grid of res[0] x res[1] x res[2] voxels given brick by brick, never held
// densely: `fill(b, values)` writes the 8^3 voxels of brick b (x fastest) and returns
// whether any is non-zero; it is called concurrently for different bricks. Non-zero voxels
// become active voxels of 8^3 leaves. Returns the number of active voxels. Throws
// InputError on I/O failure.
using VdbBrickFill = std::function<bool(const SparseGrid::BrickCoord& b, float* values)>;
size_t writeVdbBricks(const std::string& path, const int res[3], float voxelSize,
                      const Vec3& origin, const VdbBrickFill& fill,
                      const std::string& gridName = "density");

}  // namespace ears
