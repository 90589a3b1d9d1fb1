#include "media/majorant_grid.h"

#include <algorithm>
#include <cmath>

namespace ears {

namespace {

// Clips [t0, t1] of the ray o + t d to the box [lo, hi] (slab test); false when nothing is
// left. `d` need not be normalised.
// `invD`: 1 / d per axis (0 where d is 0), which the hierarchical walk computes anyway.
bool clipToBox(const Vec3& o, const Vec3& d, const float invD[3], const Vec3& lo, const Vec3& hi,
               float& t0, float& t1) {
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0f) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        float tNear = (lo[a] - o[a]) * invD[a], tFar = (hi[a] - o[a]) * invD[a];
        if (tNear > tFar) std::swap(tNear, tFar);
        t0 = std::max(t0, tNear);
        t1 = std::min(t1, tFar);
        if (!(t0 < t1)) return false;
    }
    return true;
}

bool clipToBox(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, float& t0, float& t1) {
    float invD[3];
    for (int a = 0; a < 3; ++a) invD[a] = d[a] == 0.0f ? 0.0f : 1.0f / d[a];
    return clipToBox(o, d, invD, lo, hi, t0, t1);
}

}  // namespace

IndexRounding indexRounding(const Vec3& o, const Vec3& d, const Vec3& oIndex, const Vec3& dIndex,
                            float matrixNorm, float offsetNorm) {
    const auto maxAbs = [](const Vec3& v) {
        return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    };
    constexpr float kUlps = 256.0f * 0x1p-24f;
    IndexRounding r;
    r.base = kUlps * (maxAbs(oIndex) + matrixNorm * maxAbs(o) + offsetNorm);
    r.perT = kUlps * (maxAbs(dIndex) + matrixNorm * maxAbs(d));
    if (!std::isfinite(r.base) || !std::isfinite(r.perT)) r = IndexRounding{};
    return r;
}

MajorantGrid::MajorantGrid(const GridField& field, int resolution, int cellVoxels) {
    const DenseGrid* g = field.grid();
    const int voxels[3] = {g ? g->nx() : 1, g ? g->ny() : 1, g ? g->nz() : 1};
    const int per = std::max(cellVoxels, 1);
    for (int a = 0; a < 3; ++a)
        res_[a] = resolution > 0 ? resolution : std::clamp((voxels[a] + per - 1) / per, 1, 64);
    const size_t n = size_t(res_[0]) * res_[1] * res_[2];
    max_.assign(n, Rgb(0.0f));
    excess_.assign(n, Rgb(0.0f));
    min_.assign(n, Rgb(0.0f));
    if (!g) {
        std::fill(max_.begin(), max_.end(), field.maxValue());
        std::fill(min_.begin(), min_.end(), field.minValue());
        return;
    }
    for (int z = 0; z < res_[2]; ++z)
        for (int y = 0; y < res_[1]; ++y)
            for (int x = 0; x < res_[0]; ++x) {
                // Index-space extent of the cell; the trilinear filter at any point in it
                // reads voxels floor(lo) .. ceil(hi) (clamped to the edge, as lookup does),
                // its support; one voxel more on each side bounds lookups that rounding
                // puts just outside the cell.
                const int cell[3] = {x, y, z};
                int lo[3], hi[3], sLo[3], sHi[3];
                for (int a = 0; a < 3; ++a) {
                    Vec3 u0(0.0f), u1(0.0f);
                    u0[a] = float(cell[a]) / float(res_[a]);
                    u1[a] = float(cell[a] + 1) / float(res_[a]);
                    const float i0 = field.unitToIndex(u0)[a];
                    const float i1 = field.unitToIndex(u1)[a];
                    sLo[a] = std::clamp(int(std::floor(i0)), 0, voxels[a] - 1);
                    sHi[a] = std::clamp(int(std::ceil(i1)), 0, voxels[a] - 1);
                    lo[a] = std::clamp(int(std::floor(i0)) - 1, 0, voxels[a] - 1);
                    hi[a] = std::clamp(int(std::ceil(i1)) + 1, 0, voxels[a] - 1);
                }
                Rgb mx(-kInfinity), mn(kInfinity), mxSupport(-kInfinity);
                for (int k = lo[2]; k <= hi[2]; ++k)
                    for (int j = lo[1]; j <= hi[1]; ++j)
                        for (int i = lo[0]; i <= hi[0]; ++i) {
                            const Rgb v = g->voxel(i, j, k);
                            const bool inSupport = i >= sLo[0] && i <= sHi[0] && j >= sLo[1] &&
                                                   j <= sHi[1] && k >= sLo[2] && k <= sHi[2];
                            for (int c = 0; c < 3; ++c) {
                                mx[c] = std::max(mx[c], v[c]);
                                mn[c] = std::min(mn[c], v[c]);
                                if (inSupport) mxSupport[c] = std::max(mxSupport[c], v[c]);
                            }
                        }
                for (int c = 0; c < 3; ++c) {
                    mx[c] = std::max(mx[c], 0.0f);
                    mn[c] = std::max(mn[c], 0.0f);
                    mxSupport[c] = std::max(mxSupport[c], 0.0f);
                }
                max_[index(x, y, z)] = mxSupport;
                for (int c = 0; c < 3; ++c)
                    excess_[index(x, y, z)][c] = roundedUpExcess(mxSupport[c], mx[c]);
                min_[index(x, y, z)] = mn;
            }
}

void MajorantGrid::cellOf(const Vec3& u, int cell[3]) const {
    for (int a = 0; a < 3; ++a)
        cell[a] = std::clamp(int(std::floor(u[a] * float(res_[a]))), 0, res_[a] - 1);
}

MajorantIterator MajorantIterator::single(float tMin, float tMax, const Rgb& sigmaMaj,
                                          const Rgb& sigmaMin) {
    MajorantIterator it;
    it.single_ = true;
    it.tCur_ = tMin;
    it.tEnd_ = tMax;
    it.maj_ = sigmaMaj;
    it.min_ = sigmaMin;
    return it;
}

MajorantIterator MajorantIterator::dda(const MajorantGrid& grid, const Transform& worldToUnit,
                                       const Ray& ray, float tMin, float tMax, const Rgb& scale,
                                       const IndexRounding& rounding) {
    return dda(grid, worldToUnit.applyPoint(ray.o), worldToUnit.applyVector(ray.d), tMin, tMax,
               scale, rounding);
}

MajorantIterator MajorantIterator::dda(const MajorantGrid& grid, const Vec3& o, const Vec3& d,
                                       float tMin, float tMax, const Rgb& scale,
                                       const IndexRounding& rounding) {
    MajorantIterator it;
    // Clip [tMin, tMax] to the unit cube (slab test). The direction is not normalized in
    // unit space, so t stays the world ray parameter.
    float t0 = tMin, t1 = tMax;
    if (!clipToBox(o, d, Vec3(0.0f), Vec3(1.0f), t0, t1)) return it;
    it.grid_ = &grid;
    it.tCur_ = t0;
    it.tEnd_ = t1;
    it.maj_ = scale;
    it.slack_ = rounding.slackWeight(t1);
    int cell[3];
    grid.cellOf(o + d * t0, cell);
    for (int a = 0; a < 3; ++a) {
        const int n = grid.res(a);
        it.cell_[a] = cell[a];
        if (d[a] == 0.0f) {
            it.nextT_[a] = kInfinity;
            it.deltaT_[a] = kInfinity;
            it.step_[a] = 0;
            it.stop_[a] = -2;
        } else if (d[a] > 0.0f) {
            it.nextT_[a] = (float(cell[a] + 1) / float(n) - o[a]) / d[a];
            it.deltaT_[a] = 1.0f / (float(n) * d[a]);
            it.step_[a] = 1;
            it.stop_[a] = n;
        } else {
            it.nextT_[a] = (float(cell[a]) / float(n) - o[a]) / d[a];
            it.deltaT_[a] = -1.0f / (float(n) * d[a]);
            it.step_[a] = -1;
            it.stop_[a] = -1;
        }
        // Rounding can place the first crossing behind the entry point.
        it.nextT_[a] = std::max(it.nextT_[a], t0);
    }
    return it;
}

MajorantIterator MajorantIterator::hierarchical(const HierarchicalMajorants& majorants,
                                                const Vec3& o, const Vec3& d, const Vec3& lo,
                                                const Vec3& hi, float tMin, float tMax,
                                                const Rgb& scale, const IndexRounding& rounding) {
    MajorantIterator it;
    // One reciprocal per axis serves the clip and every crossing parameter below (within an
    // ulp of dividing, which the rounding bound's 256 ulps cover).
    for (int a = 0; a < 3; ++a) {
        it.o_[a] = o[a];
        it.d_[a] = d[a];
        it.invD_[a] = d[a] == 0.0f ? 0.0f : 1.0f / d[a];
    }
    float t0 = tMin, t1 = tMax;
    if (!clipToBox(o, d, it.invD_, lo, hi, t0, t1)) return it;
    it.hier_ = &majorants;
    it.tCur_ = t0;
    it.tEnd_ = t1;
    it.maj_ = scale;
    it.slack_ = rounding.slackWeight(t1);
    const float kBlockCells = float(majorants.blockCells());
    const Vec3 p = o + d * t0;
    for (int a = 0; a < 3; ++a) {
        const int n = majorants.blocks(a);
        const int cell = std::clamp(int(std::floor(p[a] / kBlockCells)), 0, n - 1);
        it.cell_[a] = cell;
        if (d[a] == 0.0f) {
            it.nextT_[a] = kInfinity;
            it.deltaT_[a] = kInfinity;
            it.step_[a] = 0;
            it.stop_[a] = -2;
        } else if (d[a] > 0.0f) {
            it.nextT_[a] = (float(cell + 1) * kBlockCells - o[a]) * it.invD_[a];
            it.deltaT_[a] = kBlockCells * it.invD_[a];
            it.step_[a] = 1;
            it.stop_[a] = n;
        } else {
            it.nextT_[a] = (float(cell) * kBlockCells - o[a]) * it.invD_[a];
            it.deltaT_[a] = -kBlockCells * it.invD_[a];
            it.step_[a] = -1;
            it.stop_[a] = -1;
        }
        it.nextT_[a] = std::max(it.nextT_[a], t0);
    }
    // Most rays start in a non-empty block: set up its cell walk now rather than on the
    // first next().
    if (majorants.blockMax(it.cell_[0], it.cell_[1], it.cell_[2]) > 0.0f) it.enterBlock();
    return it;
}

bool MajorantIterator::enterNextBlock(MajorantSegment& seg) {
    const float t0 = tCur_;
    while (tCur_ < tEnd_ && !(hier_->blockMax(cell_[0], cell_[1], cell_[2]) > 0.0f)) advanceBlock();
    if (tCur_ > t0 || !(tCur_ < tEnd_)) {
        seg = {t0, std::min(tCur_, tEnd_), Rgb(0.0f), Rgb(0.0f)};
        return false;
    }
    enterBlock();
    return true;
}

void MajorantIterator::enterBlock() {
    int axis = 0;
    if (nextT_[1] < nextT_[axis]) axis = 1;
    if (nextT_[2] < nextT_[axis]) axis = 2;
    blockExitT_ = std::min(nextT_[axis], tEnd_);
    for (int a = 0; a < 3; ++a) {
        const float p = o_[a] + d_[a] * tCur_;
        const int first = cell_[a] * hier_->blockCells();
        const int last = std::min(first + hier_->blockCells(), hier_->cells(a)) - 1;
        const int b = std::clamp(int(std::floor(p)), first, last);
        inner_[a] = b;
        if (d_[a] == 0.0f) {
            innerNextT_[a] = kInfinity;
            innerDeltaT_[a] = kInfinity;
            innerStop_[a] = -2;
        } else if (d_[a] > 0.0f) {
            innerNextT_[a] = (float(b + 1) - o_[a]) * invD_[a];
            innerDeltaT_[a] = invD_[a];
            innerStop_[a] = last + 1;
        } else {
            innerNextT_[a] = (float(b) - o_[a]) * invD_[a];
            innerDeltaT_[a] = -invD_[a];
            innerStop_[a] = first - 1;
        }
        innerNextT_[a] = std::max(innerNextT_[a], tCur_);
    }
    inBlock_ = true;
}

}  // namespace ears
