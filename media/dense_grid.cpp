#include "media/dense_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/log.h"

namespace ears {

DenseGrid::DenseGrid(int nx, int ny, int nz, int channels, std::vector<float> data)
    : nx_(nx), ny_(ny), nz_(nz), channels_(channels), data_(std::move(data)) {
    if (nx <= 0 || ny <= 0 || nz <= 0) throw std::invalid_argument("grid resolution must be > 0");
    if (channels != 1 && channels != 3)
        throw std::invalid_argument("grids hold 1 or 3 channels, not " + std::to_string(channels));
    if (data_.size() != voxelCount() * size_t(channels))
        throw std::invalid_argument("grid data size does not match its resolution");
    max_ = Rgb(-kInfinity);
    min_ = Rgb(kInfinity);
    for (int z = 0; z < nz_; ++z)
        for (int y = 0; y < ny_; ++y)
            for (int x = 0; x < nx_; ++x) {
                const Rgb v = voxel(x, y, z);
                for (int c = 0; c < 3; ++c) {
                    max_[c] = std::max(max_[c], v[c]);
                    min_[c] = std::min(min_[c], v[c]);
                }
            }
}

void clampSmallNegatives(std::vector<float>& data, const std::string& source) {
    float largest = 0, mostNegative = 0;
    for (size_t i = 0; i < data.size(); ++i) {
        if (!std::isfinite(data[i]))
            throw InputError(source + ": non-finite grid value at index " + std::to_string(i));
        largest = std::max(largest, std::fabs(data[i]));
        mostNegative = std::min(mostNegative, data[i]);
    }
    if (mostNegative >= 0) return;
    if (-mostNegative > 0.01f * largest)
        throw InputError(source + ": negative grid value " + std::to_string(mostNegative) +
                         " (volume data must be >= 0; the largest magnitude is " +
                         std::to_string(largest) + ")");
    size_t count = 0;
    for (float& v : data)
        if (v < 0) v = 0, ++count;
    logWarning(source + ": clamped " + std::to_string(count) +
               " slightly negative grid values (down to " + std::to_string(mostNegative) +
               ") to 0");
}

}  // namespace ears
