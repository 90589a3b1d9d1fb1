// Conservative bounds of a density over a ray, segment by segment.
//
// MajorantGrid: a coarse grid over the unit cube of a GridField holding, per cell, the
// maximum and minimum of every value the trilinear filter can produce inside the cell
// (the extrema of all voxels whose support overlaps it, i.e. the one-voxel neighbourhood).
// Empty space gets majorant 0, so a ray through an empty cell costs one DDA step.
//
// MajorantIterator: a small value type (no allocation, no virtual calls) that yields the
// segments [tMin, tMax) of a world ray over which the majorant is constant: either one
// closed-form segment (homogeneous and constant media) or the cells of a MajorantGrid
// visited by a 3D DDA.
#pragma once

#include <algorithm>
#include <vector>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "media/grid_field.h"

namespace ears {

struct MajorantSegment {
    float tMin = 0, tMax = 0;  // world ray parameters
    Rgb sigmaMaj;              // sigma_t <= sigmaMaj everywhere on the segment
    Rgb sigmaMin;              // sigma_t >= sigmaMin everywhere on the segment (control)
};

class MajorantGrid {
public:
    MajorantGrid() = default;
    // Bounds of `field` (not yet multiplied by any scale). A resolution of 0 per axis picks
    // one cell per ~4 voxels, between 1 and 64 cells.
    explicit MajorantGrid(const GridField& field, int resolution = 0);

    int res(int axis) const { return res_[axis]; }
    const Rgb& maxAt(int x, int y, int z) const { return max_[index(x, y, z)]; }
    const Rgb& minAt(int x, int y, int z) const { return min_[index(x, y, z)]; }
    // Cell containing a unit-cube point (clamped into the grid).
    void cellOf(const Vec3& u, int cell[3]) const;

private:
    size_t index(int x, int y, int z) const { return (size_t(z) * res_[1] + y) * res_[0] + x; }
    int res_[3] = {0, 0, 0};
    std::vector<Rgb> max_, min_;
};

class MajorantIterator {
public:
    // Nothing to iterate (a ray that misses the medium).
    MajorantIterator() = default;
    // One segment [tMin, tMax] with constant bounds.
    static MajorantIterator single(float tMin, float tMax, const Rgb& sigmaMaj,
                                   const Rgb& sigmaMin);
    // The cells of `grid` crossed by the world ray within [tMin, tMax]; `worldToUnit` maps
    // the world into the grid's unit cube, `scale` multiplies the stored bounds.
    static MajorantIterator dda(const MajorantGrid& grid, const Transform& worldToUnit,
                                const Ray& ray, float tMin, float tMax, const Rgb& scale);
    // The same with the ray already in the grid's unit cube: origin `o`, direction `d` (not
    // normalised; t stays the world ray parameter).
    static MajorantIterator dda(const MajorantGrid& grid, const Vec3& o, const Vec3& d, float tMin,
                                float tMax, const Rgb& scale);

    // Writes the next segment and returns true, or returns false at the end. Inline: the
    // walks call it once per cell crossed.
    bool next(MajorantSegment& seg) {
        if (!(tCur_ < tEnd_)) return false;
        if (single_) {
            seg = {tCur_, tEnd_, maj_, min_};
            tCur_ = tEnd_;
            return true;
        }
        if (!grid_) return false;
        int axis = 0;
        if (nextT_[1] < nextT_[axis]) axis = 1;
        if (nextT_[2] < nextT_[axis]) axis = 2;
        const float tExit = std::min(nextT_[axis], tEnd_);
        seg.tMin = tCur_;
        seg.tMax = tExit;
        seg.sigmaMaj = grid_->maxAt(cell_[0], cell_[1], cell_[2]) * maj_;
        seg.sigmaMin = grid_->minAt(cell_[0], cell_[1], cell_[2]) * maj_;
        tCur_ = tExit;
        cell_[axis] += step_[axis];
        if (cell_[axis] == stop_[axis]) tCur_ = tEnd_;
        nextT_[axis] += deltaT_[axis];
        return true;
    }

private:
    const MajorantGrid* grid_ = nullptr;
    bool single_ = false;
    float tCur_ = 0, tEnd_ = 0;
    Rgb maj_, min_;  // single segment bounds, or the grid scale
    int cell_[3] = {0, 0, 0}, step_[3] = {0, 0, 0}, stop_[3] = {0, 0, 0};
    float nextT_[3] = {0, 0, 0}, deltaT_[3] = {0, 0, 0};
};

}  // namespace ears
