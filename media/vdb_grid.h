// OpenVDB FloatGrid loading. The sparse grid is converted at load time into a DenseGrid
// over its active bounding box plus one voxel of zero padding, so lookups need no OpenVDB
// accessors (thread-safe, no per-thread state) and OpenVDB's headers stay in vdb_grid.cpp.
#pragma once

#include <memory>
#include <string>

#include "core/transform.h"
#include "core/vec.h"
#include "media/dense_grid.h"

namespace ears {

struct VdbGrid {
    std::shared_ptr<const DenseGrid> grid;  // node-centred samples
    Transform unitToWorld;                  // unit cube of `grid` -> the VDB's world space
    float voxelSize = 0;                    // the largest voxel edge in the VDB's world space
};

// Loads the FloatGrid `gridName` from `path`. Throws InputError naming the file when it is
// missing or unreadable, has no grid of that name (listing the grids it has), the grid is
// not a float grid, its transform is not affine, it is too large to densify, or it holds
// negative values (level sets are not densities).
VdbGrid loadVdbGrid(const std::string& path, const std::string& gridName = "density");

// Writes channel 0 of `grid` as an OpenVDB FloatGrid named `gridName` (only non-zero voxels
// are stored), voxel (i, j, k) centred at origin + voxelSize * (i, j, k). For generated
// scenes and tests that must not include OpenVDB themselves. Throws InputError on I/O
// failure.
void writeVdbGrid(const std::string& path, const DenseGrid& grid, float voxelSize,
                  const Vec3& origin, const std::string& gridName = "density");

}  // namespace ears
