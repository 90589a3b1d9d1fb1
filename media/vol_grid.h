// Mitsuba's binary `gridvolume` format (.vol): bytes 'V' 'O' 'L' 3, int32 encoding
// (1 = float32), int32 xres, yres, zres, int32 channels (1 or 3), six float32 bounding box
// values (min xyz, max xyz), then xres*yres*zres*channels float32 values, x fastest
// (channels interleaved). Little-endian.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/vec.h"
#include "media/dense_grid.h"

namespace ears {

struct VolFile {
    std::shared_ptr<const DenseGrid> grid;
    Bounds3 bounds;  // the file's bounding box
};

// Throws InputError naming the file for a missing/short/malformed file, an unsupported
// encoding or channel count, non-finite or negative values.
VolFile readVolFile(const std::string& path);

// Writes a float32 .vol file (for tests and generated scenes). Throws InputError on I/O
// failure.
void writeVolFile(const std::string& path, const DenseGrid& grid, const Bounds3& bounds);

}  // namespace ears
