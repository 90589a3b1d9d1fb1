#include "media/majorant_walk_cost.h"

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/tracking.h"

namespace ears {

MajorantWalkCost estimateMajorantWalkCost(const HeterogeneousMedium& medium, int lines,
                                          uint64_t seed) {
    MajorantWalkCost cost;
    const Bounds3 box = medium.bounds();
    const Vec3 extent = box.extent();
    const float reach = length(extent);
    if (lines <= 0 || !(reach > 0) || !std::isfinite(reach)) return cost;
    Pcg32 rng(seed, 1);
    for (int i = 0; i < lines; ++i) {
        const Vec3 u(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        const Vec3 d = squareToUniformSphere(rng.next2D());
        const Ray ray{box.lo + extent * u - d * reach, d};
        TrackingWork work;
        // A line's walk stops here: in a medium this dense every walk costs at least this
        // much whatever the cells, and the estimate (two of them at start-up) must stay
        // short; without it an extinction of 1e8 took minutes before the render began. Cut
        // walks cover different distances under the two cell sizes, so where many lines
        // are cut the comparison of the sizes is rough; only speed depends on it.
        work.limit = kMaxCollisionsPerLine;
        uint64_t nulls = 0;
        sampleMajorantWalk(
            medium, ray, 0.0f, 2.0f * reach, 0, rng, work,
            [&](const Vec3&, const MediumSample& ms, const Rgb& sigmaMaj, const Rgb&) {
                // A real collision (probability sigma_t / sigma_maj) ends it.
                if (rng.nextFloat() * sigmaMaj[0] < ms.sigmaT()[0]) return false;
                ++nulls;
                return true;
            });
        cost.segments += double(work.segments);
        cost.nullCollisions += double(nulls);
        cost.mostCollisions = std::max(cost.mostCollisions, work.collisions);
    }
    cost.segments /= lines;
    cost.nullCollisions /= lines;
    return cost;
}

}  // namespace ears
