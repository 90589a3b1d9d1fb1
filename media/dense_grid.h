// A dense 3D array of voxel values (1 or 3 channels, x fastest) with trilinear lookup.
// Every grid format (.vol, OpenVDB, test-made arrays) is converted into this at load time:
// read-only afterwards, so lookups are thread-safe without per-thread accessors.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

class DenseGrid {
public:
    // `data` holds nx * ny * nz * channels floats, channel fastest, then x, y, z.
    // Throws std::invalid_argument on inconsistent sizes or channels other than 1 and 3.
    DenseGrid(int nx, int ny, int nz, int channels, std::vector<float> data);

    int nx() const { return nx_; }
    int ny() const { return ny_; }
    int nz() const { return nz_; }
    int channels() const { return channels_; }
    size_t voxelCount() const { return size_t(nx_) * ny_ * nz_; }
    const std::vector<float>& data() const { return data_; }

    // Voxel value; a single channel is replicated into all three.
    Rgb voxel(int x, int y, int z) const {
        const size_t i = ((size_t(z) * ny_ + y) * nx_ + x) * channels_;
        return channels_ == 1 ? Rgb(data_[i]) : Rgb(data_[i], data_[i + 1], data_[i + 2]);
    }
    // Trilinear interpolation at continuous index coordinates (voxel centres at integers),
    // clamped to the edge voxels. Inline, with a scalar path for one channel: the media
    // call it at every tentative collision.
    EARS_ALWAYS_INLINE Rgb lookup(const Vec3& index) const {
        const int res[3] = {nx_, ny_, nz_};
        int i0[3], i1[3];
        float w[3];
        for (int a = 0; a < 3; ++a) {
            const float p = clampValue(index[a], 0.0f, float(res[a] - 1));
            const float f = std::floor(p);
            i0[a] = std::min(int(f), res[a] - 1);
            i1[a] = std::min(i0[a] + 1, res[a] - 1);
            w[a] = p - f;
        }
        if (channels_ == 1) {
            const float* d = data_.data();
            const size_t y0 = size_t(i0[1]) * nx_, y1 = size_t(i1[1]) * nx_;
            const size_t z0 = size_t(i0[2]) * nx_ * ny_, z1 = size_t(i1[2]) * nx_ * ny_;
            // The same arithmetic as the RGB path, so one- and three-channel grids agree.
            const auto lerp = [](float a, float b, float t) { return a * (1 - t) + b * t; };
            const auto row = [&](size_t base) {
                return lerp(d[base + i0[0]], d[base + i1[0]], w[0]);
            };
            const float c00 = row(z0 + y0), c10 = row(z0 + y1);
            const float c01 = row(z1 + y0), c11 = row(z1 + y1);
            return Rgb(lerp(lerp(c00, c10, w[1]), lerp(c01, c11, w[1]), w[2]));
        }
        const auto lerpRgb = [](const Rgb& a, const Rgb& b, float t) {
            return a * (1 - t) + b * t;
        };
        const Rgb c00 = lerpRgb(voxel(i0[0], i0[1], i0[2]), voxel(i1[0], i0[1], i0[2]), w[0]);
        const Rgb c10 = lerpRgb(voxel(i0[0], i1[1], i0[2]), voxel(i1[0], i1[1], i0[2]), w[0]);
        const Rgb c01 = lerpRgb(voxel(i0[0], i0[1], i1[2]), voxel(i1[0], i0[1], i1[2]), w[0]);
        const Rgb c11 = lerpRgb(voxel(i0[0], i1[1], i1[2]), voxel(i1[0], i1[1], i1[2]), w[0]);
        return lerpRgb(lerpRgb(c00, c10, w[1]), lerpRgb(c01, c11, w[1]), w[2]);
    }
    // The nearest voxel's value (Mitsuba's filter_type="nearest"), clamped to the edges.
    Rgb lookupNearest(const Vec3& index) const {
        const int x = int(std::floor(clampValue(index.x, 0.0f, float(nx_ - 1)) + 0.5f));
        const int y = int(std::floor(clampValue(index.y, 0.0f, float(ny_ - 1)) + 0.5f));
        const int z = int(std::floor(clampValue(index.z, 0.0f, float(nz_ - 1)) + 0.5f));
        return voxel(std::min(x, nx_ - 1), std::min(y, ny_ - 1), std::min(z, nz_ - 1));
    }

    Rgb maxValue() const { return max_; }
    Rgb minValue() const { return min_; }

private:
    int nx_, ny_, nz_, channels_;
    std::vector<float> data_;
    Rgb max_, min_;
};

// Volume data must be non-negative. Filtered or resampled grids often carry tiny negative
// ringing (e.g. -0.004 in a grid of maximum 1.5): values down to -1% of the largest
// magnitude are clamped to 0 with one warning naming `source`; anything more negative
// is an error (InputError naming `source`), since it would make sigma_t negative.
// Also rejects non-finite values.
void clampSmallNegatives(std::vector<float>& data, const std::string& source);

}  // namespace ears
