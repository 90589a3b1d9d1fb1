#include "render/cost_calibration.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/medium.h"
#include "scene/scene.h"

namespace ears {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kRounds = 5;
constexpr int kRaysPerRound = 4000;
constexpr int kLookupsPerRound = 20000;
constexpr int kSegmentRaysPerRound = 2000;

// Median seconds per operation of `round()` (which returns its operation count).
template <class Round>
double secondsPerOperation(Round&& round) {
    std::vector<double> perOp;
    for (int r = 0; r < kRounds; ++r) {
        const auto start = Clock::now();
        const double ops = round();
        const double s = std::chrono::duration<double>(Clock::now() - start).count();
        if (ops > 0) perOp.push_back(s / ops);
    }
    if (perOp.empty()) return 0;
    std::nth_element(perOp.begin(), perOp.begin() + perOp.size() / 2, perOp.end());
    return perOp[perOp.size() / 2];
}

Vec3 pointIn(const Bounds3& b, Pcg32& rng) {
    return b.lo + b.extent() * Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
}

// Keeps results alive so that the timed loops are not optimised away.
volatile float gSink = 0;

}  // namespace

CostCalibration calibrateWorkCost(const Scene& scene) {
    CostCalibration c;
    c.model.mode = CostMode::Work;
    if (!scene.hasMedia()) return c;
    Pcg32 rng(0x5eed, 7);
    const Bounds3 sceneBounds = scene.bounds();
    c.raySeconds = secondsPerOperation([&] {
        float sink = 0;
        for (int i = 0; i < kRaysPerRound; ++i) {
            Ray ray;
            ray.o = pointIn(sceneBounds, rng);
            ray.d = squareToUniformSphere(rng.next2D());
            SurfaceInteraction si;
            if (scene.intersect(ray, si)) sink += si.t;
        }
        gSink = sink;
        return double(kRaysPerRound);
    });
    Bounds3 mediaBounds = scene.mediaBounds();
    if (!mediaBounds.valid()) mediaBounds = sceneBounds;
    // Every medium of the scene in turn: one weight for all, their average.
    double lookup = 0, segment = 0;
    int media = 0;
    for (const auto& medium : scene.media) {
        const Medium& m = *medium;
        lookup += secondsPerOperation([&] {
            float sink = 0;
            for (int i = 0; i < kLookupsPerRound; ++i)
                sink += m.at(pointIn(mediaBounds, rng)).sigmaS.r;
            gSink = sink;
            return double(kLookupsPerRound);
        });
        segment += secondsPerOperation([&] {
            double segments = 0;
            for (int i = 0; i < kSegmentRaysPerRound; ++i) {
                Ray ray;
                ray.o = pointIn(mediaBounds, rng);
                ray.d = squareToUniformSphere(rng.next2D());
                MajorantIterator it = m.majorants(ray, 0.0f, length(mediaBounds.extent()));
                MajorantSegment seg;
                while (it.next(seg)) segments += 1;
            }
            return segments;
        });
        ++media;
    }
    c.lookupSeconds = lookup / media;
    c.segmentSeconds = segment / media;
    if (c.raySeconds > 0) {
        c.model.perLookup = c.lookupSeconds / c.raySeconds;
        c.model.perSegment = c.segmentSeconds / c.raySeconds;
    }
    return c;
}

}  // namespace ears
