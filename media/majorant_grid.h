// Conservative bounds of a density over a ray, segment by segment.
//
// MajorantGrid: a coarse grid over the unit cube of a GridField holding, per cell, the
// maximum of every value the trilinear filter can produce inside the cell (the voxels its
// lookups read), what the voxels one step further out add to it (for lookups that rounding
// places just outside the cell: see IndexRounding), and the minimum over both. Empty space
// gets majorant 0, so a ray through an empty cell costs one DDA step.
//
// MajorantIterator: a small value type (no allocation, no virtual calls) that yields the
// segments [tMin, tMax) of a world ray over which the majorant is constant: either one
// closed-form segment (homogeneous and constant media), the cells of a MajorantGrid
// visited by a 3D DDA, or the blocks and cells of a sparse grid's
// HierarchicalMajorants (a DDA over blocks, and inside each non-empty block one over its
// cells; consecutive empty blocks come out as a single segment of majorant 0).
#pragma once

#include <algorithm>
#include <vector>

#include "core/rgb.h"
#include "core/transform.h"
#include "core/vec.h"
#include "media/grid_field.h"
#include "media/hierarchical_majorants.h"

namespace ears {

// How far (in voxels) a walk's lookup points can stray, by rounding, from the cells its DDA
// places them in: at most base + perT t at ray parameter t. A lookup that far outside a cell
// gives weight at most 3 e to the voxels beyond the cell's own (e = the error, trilinear
// weights, three axes; a nearest lookup none while e < 1/2), so the cell's bound adds
// slackWeight = min(1, 3 e) times their excess over its maximum. The bound comes from the
// magnitudes of the ray's world and index coordinates (indexRounding).
struct IndexRounding {
    float base = 1, perT = 0;  // the default: a whole voxel, the slack of pbrt-v4

    float slackWeight(float t) const { return std::min(1.0f, 3.0f * (base + perT * t)); }
};

// The bound for a ray with world origin and direction (o, d), (oIndex, dIndex) in index
// coordinates, placed by the affine map index = M world + b with max-row-sum norm
// `matrixNorm` = |M| and `offsetNorm` = max |b_i|: 256 units in the last place of the
// magnitudes the walk and the DDA compute with. That covers the position o + t d, the 3x4
// map (three products and three sums), the DDA's crossing parameters, and tens of DDA steps
// each accumulating a rounding of t: a generous bound, still a few thousandths of a voxel
// in an ordinary scene.
IndexRounding indexRounding(const Vec3& o, const Vec3& d, const Vec3& oIndex, const Vec3& dIndex,
                            float matrixNorm, float offsetNorm);

struct MajorantSegment {
    float tMin = 0, tMax = 0;  // world ray parameters
    Rgb sigmaMaj;              // sigma_t <= sigmaMaj everywhere on the segment
    Rgb sigmaMin;              // sigma_t >= sigmaMin everywhere on the segment (control)
};

class MajorantGrid {
public:
    MajorantGrid() = default;
    // Bounds of `field` (not yet multiplied by any scale). A resolution of 0 per axis picks
    // one cell per ~`cellVoxels` voxels, between 1 and 64 cells.
    explicit MajorantGrid(const GridField& field, int resolution = 0, int cellVoxels = 4);

    int res(int axis) const { return res_[axis]; }
    // The maximum over the voxels a lookup in the cell reads; what the voxels one step
    // beyond add to it; the minimum over both.
    const Rgb& maxAt(int x, int y, int z) const { return max_[index(x, y, z)]; }
    const Rgb& excessAt(int x, int y, int z) const { return excess_[index(x, y, z)]; }
    const Rgb& minAt(int x, int y, int z) const { return min_[index(x, y, z)]; }
    // Cell containing a unit-cube point (clamped into the grid).
    void cellOf(const Vec3& u, int cell[3]) const;

private:
    size_t index(int x, int y, int z) const { return (size_t(z) * res_[1] + y) * res_[0] + x; }
    int res_[3] = {0, 0, 0};
    std::vector<Rgb> max_, excess_, min_;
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
    // `rounding` bounds the walk's index error (the default: a whole voxel).
    static MajorantIterator dda(const MajorantGrid& grid, const Transform& worldToUnit,
                                const Ray& ray, float tMin, float tMax, const Rgb& scale,
                                const IndexRounding& rounding = {});
    // The same with the ray already in the grid's unit cube: origin `o`, direction `d` (not
    // normalised; t stays the world ray parameter).
    static MajorantIterator dda(const MajorantGrid& grid, const Vec3& o, const Vec3& d, float tMin,
                                float tMax, const Rgb& scale, const IndexRounding& rounding = {});

    // The cells of a sparse grid's majorants crossed within [tMin, tMax] by a ray in cell
    // coordinates (index coordinates / majorants.cellVoxels()): origin `o`, direction `d`
    // (t stays the world ray parameter), clipped to the box [lo, hi] of the same coordinates.
    static MajorantIterator hierarchical(const HierarchicalMajorants& majorants, const Vec3& o,
                                         const Vec3& d, const Vec3& lo, const Vec3& hi, float tMin,
                                         float tMax, const Rgb& scale,
                                         const IndexRounding& rounding = {});

    // Writes the next segment and returns true, or returns false at the end. Inline: the
    // walks call it once per cell crossed.
    EARS_ALWAYS_INLINE bool next(MajorantSegment& seg) {
        if (!(tCur_ < tEnd_)) return false;
        if (single_) {
            seg = {tCur_, tEnd_, maj_, min_};
            tCur_ = tEnd_;
            return true;
        }
        if (hier_) {
            // Crossing into the next non-empty block (or over a run of empty ones, which
            // is a segment of its own) is out of line; the step inside a block is not.
            if (!inBlock_ && !enterNextBlock(seg)) return true;
            int axis = 0;
            if (innerNextT_[1] < innerNextT_[axis]) axis = 1;
            if (innerNextT_[2] < innerNextT_[axis]) axis = 2;
            float tExit = std::min(innerNextT_[axis], blockExitT_);
            // The last cell along an axis ends where the block does (no gap by rounding).
            const bool leaving =
                !(tExit < blockExitT_) || inner_[axis] + step_[axis] == innerStop_[axis];
            if (leaving) tExit = blockExitT_;
            seg.tMin = tCur_;
            seg.tMax = tExit;
            const float* bounds = hier_->cellBounds(inner_[0], inner_[1], inner_[2]);
            seg.sigmaMaj = maj_ * (bounds[0] + slack_ * bounds[1]);
            seg.sigmaMin = maj_ * bounds[2];
            if (leaving) {
                inBlock_ = false;
                advanceBlock();
            } else {
                tCur_ = tExit;
                inner_[axis] += step_[axis];
                innerNextT_[axis] += innerDeltaT_[axis];
            }
            return true;
        }
        if (!grid_) return false;
        int axis = 0;
        if (nextT_[1] < nextT_[axis]) axis = 1;
        if (nextT_[2] < nextT_[axis]) axis = 2;
        const float tExit = std::min(nextT_[axis], tEnd_);
        seg.tMin = tCur_;
        seg.tMax = tExit;
        seg.sigmaMaj = (grid_->maxAt(cell_[0], cell_[1], cell_[2]) +
                        grid_->excessAt(cell_[0], cell_[1], cell_[2]) * slack_) *
                       maj_;
        seg.sigmaMin = grid_->minAt(cell_[0], cell_[1], cell_[2]) * maj_;
        tCur_ = tExit;
        cell_[axis] += step_[axis];
        if (cell_[axis] == stop_[axis]) tCur_ = tEnd_;
        nextT_[axis] += deltaT_[axis];
        return true;
    }

private:
    // Moves the block DDA to the next block; tCur_ becomes the exit from the current one.
    void advanceBlock() {
        int axis = 0;
        if (nextT_[1] < nextT_[axis]) axis = 1;
        if (nextT_[2] < nextT_[axis]) axis = 2;
        tCur_ = std::min(nextT_[axis], tEnd_);
        cell_[axis] += step_[axis];
        if (cell_[axis] == stop_[axis]) tCur_ = tEnd_;
        nextT_[axis] += deltaT_[axis];
    }
    // Starts the cell DDA inside the current (non-empty) block at tCur_.
    void enterBlock();
    // Skips empty blocks from tCur_ and enters the next non-empty one. Returns false when
    // it passed a run of empty blocks (then written to `seg`, majorant 0) or reached the
    // end; true when a block was entered and its first cell is next.
    bool enterNextBlock(MajorantSegment& seg);

    const MajorantGrid* grid_ = nullptr;
    const HierarchicalMajorants* hier_ = nullptr;
    bool single_ = false;
    float tCur_ = 0, tEnd_ = 0;
    Rgb maj_, min_;    // single segment bounds, or the grid scale
    float slack_ = 1;  // IndexRounding::slackWeight of the walk's end
    int cell_[3] = {0, 0, 0}, step_[3] = {0, 0, 0}, stop_[3] = {0, 0, 0};
    float nextT_[3] = {0, 0, 0}, deltaT_[3] = {0, 0, 0};
    // Hierarchical walks: the ray in cell coordinates, and the DDA over the cells of the
    // current block (cell_ ... deltaT_ then walk the blocks). Set by hierarchical() and
    // enterBlock() before any use, and deliberately not initialised otherwise: every
    // single-segment and dense walk would pay for zeroing them.
    bool inBlock_ = false;
    float o_[3], d_[3], invD_[3];
    float blockExitT_;
    int inner_[3], innerStop_[3];
    float innerNextT_[3], innerDeltaT_[3];
};

}  // namespace ears
