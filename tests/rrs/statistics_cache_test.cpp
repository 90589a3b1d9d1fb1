// The statistics cache against a brute-force computation over synthetic sample streams,
// concurrent splatting, octree splits, deepest-usable lookup and the memory cap.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/process_group.h"
#include "core/rng.h"
#include "core/warp.h"
#include "rrs/statistics_cache.h"
#include "support/statistics.h"

namespace ears {
namespace {

const Bounds3 kBounds{Vec3(-1.0f, 0.0f, 2.0f), Vec3(3.0f, 1.0f, 4.0f)};

struct Sample {
    VertexKind kind;
    Vec3 p, d;
    Rgb sum, sumSq;
    double cost;
    int n;
};

std::vector<Sample> makeStream(size_t count, uint64_t seed) {
    Pcg32 rng(seed, 1);
    std::vector<Sample> out(count);
    for (Sample& s : out) {
        s.kind = rng.nextFloat() < 0.3f ? VertexKind::Medium : VertexKind::Surface;
        s.p =
            kBounds.lo + kBounds.extent() * Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        s.d = squareToUniformSphere(rng.next2D());
        s.n = 1 + int(rng.nextUint() % 3);
        for (int c = 0; c < 3; ++c) {
            float sum = 0, sumSq = 0;
            for (int j = 0; j < s.n; ++j) {
                const float v = std::exp(3.0f * rng.nextFloat() - 2.0f) * float(c + 1);
                sum += v;
                sumSq += v * v;
            }
            s.sum[c] = sum;
            s.sumSq[c] = sumSq;
        }
        s.cost = s.n * (1 + rng.nextUint() % 7);
    }
    return out;
}

// Independent re-implementation of the leaf cell of the pre-split 8^3 grid and of the
// direction bin (from the notes' formula), as the brute-force key.
int bruteCell(const Vec3& p) {
    int idx = 0;
    for (int a = 0; a < 3; ++a) {
        const double t = (double(p[a]) - kBounds.lo[a]) / (double(kBounds.hi[a]) - kBounds.lo[a]);
        idx = idx * 8 + std::clamp(int(std::floor(t * 8)), 0, 7);
    }
    return idx;
}

int bruteBin(const Vec3& d) {
    const double u = (d.z + 1.0) / 2.0;
    double v = std::atan2(double(d.y), double(d.x)) / (2 * M_PI);
    if (v < 0) v += 1;
    return std::min(int(u * 4), 3) * 4 + std::min(int(v * 4), 3);
}

using Key = std::tuple<int, int, int>;  // kind, cell, bin
std::map<Key, BinTotals> bruteForce(const std::vector<Sample>& stream) {
    std::map<Key, BinTotals> m;
    for (const Sample& s : stream) {
        BinTotals& t = m[{int(s.kind), bruteCell(s.p), bruteBin(s.d)}];
        t.count += s.n;
        for (int c = 0; c < 3; ++c) {
            t.sum[c] += s.sum[c];
            t.sumSq[c] += s.sumSq[c];
        }
        t.cost += s.cost;
    }
    return m;
}

CacheParams noSplitParams() {
    CacheParams p;
    p.bounds = kBounds;
    p.usableThreshold = 1;
    p.splitThreshold = uint64_t(1) << 62;
    return p;
}

void expectMatchesBruteForce(const StatisticsCache& cache, const std::vector<Sample>& stream) {
    const auto expected = bruteForce(stream);
    for (const Sample& s : stream) {
        const BinTotals& e = expected.at({int(s.kind), bruteCell(s.p), bruteBin(s.d)});
        const BinTotals t = cache.totals(s.kind, s.p, s.d, 3);
        ASSERT_EQ(t.count, e.count);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(t.sum[c], e.sum[c], 1e-9 * e.sum[c]);
            EXPECT_NEAR(t.sumSq[c], e.sumSq[c], 1e-9 * e.sumSq[c]);
        }
        EXPECT_NEAR(t.cost, e.cost, 1e-9 * e.cost);

        // Derived per-bin factors (usable threshold 1: the leaf is used).
        const BinEstimate est = cache.lookup(s.kind, s.p, s.d);
        ASSERT_TRUE(est.valid);
        EXPECT_EQ(est.depth, 3);
        const double meanCost = e.cost / e.count;
        for (int c = 0; c < 3; ++c) {
            const double mean = e.sum[c] / e.count, second = e.sumSq[c] / e.count;
            EXPECT_NEAR(est.mean[c], mean, 1e-5 * mean);
            EXPECT_NEAR(est.factorR[c], second / meanCost, 1e-5 * second / meanCost);
            const double var = std::max(second - mean * mean, 0.0) / meanCost;
            EXPECT_NEAR(est.factorS[c], var, 1e-5 * second / meanCost);
        }
    }
}

TEST(StatisticsCache, DirectionBinsAreEqualAreaAndMatchTheFormula) {
    Pcg32 rng(5, 9);
    std::vector<double> counts(16, 0.0);
    const int n = 160000;
    for (int i = 0; i < n; ++i) {
        const Vec3 d = squareToUniformSphere(rng.next2D());
        const int bin = StatisticsCache::directionBin(d);
        ASSERT_EQ(bin, bruteBin(d));
        counts[bin] += 1;
    }
    const test::ChiSquareResult r = test::chiSquareTest(counts, std::vector<double>(16, n / 16.0));
    EXPECT_GT(r.pValue, 1e-4) << r.message;
    EXPECT_EQ(StatisticsCache::directionBin(Vec3(0, 0, 1)), 15 - 3);  // u = 1 clamps to row 3
    EXPECT_EQ(StatisticsCache::directionBin(Vec3(0, 0, -1)), 0);
    // Azimuthal boundaries as atan2 puts them (including signed zeros). Angles within
    // rounding of a boundary are binned exactly by the quadrant test, not as the rounded
    // atan2 would: (-1, 1e-30) is just below pi, bin 1, where double atan2 rounds to pi.
    EXPECT_EQ(StatisticsCache::directionBin(Vec3(-1, 1e-30f, 0)), 2 * 4 + 1);
    for (const Vec3& d :
         {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -0.0f, 0), Vec3(0, -1, 0),
          Vec3(1, -0.0f, 0), Vec3(0.0f, 0.0f, 0.3f), Vec3(-0.0f, 1, 0), Vec3(1e-30f, -1, 0)})
        EXPECT_EQ(StatisticsCache::directionBin(d), bruteBin(d)) << d.x << " " << d.y;
}

TEST(StatisticsCache, PresplitIsAnEightCubedGrid) {
    StatisticsCache cache(noSplitParams());
    EXPECT_EQ(cache.leafCount(VertexKind::Surface), 512u);
    EXPECT_EQ(cache.leafCount(VertexKind::Medium), 512u);
    EXPECT_EQ(cache.nodeCount(), 2u * (1 + 8 + 64 + 512));
    EXPECT_EQ(cache.leafDepth(VertexKind::Surface, kBounds.center()), 3);
    // Empty bins are reported as such.
    EXPECT_FALSE(cache.lookup(VertexKind::Surface, kBounds.center(), Vec3(0, 0, 1)).valid);
}

TEST(StatisticsCache, MomentsAndCostMatchBruteForce) {
    const std::vector<Sample> stream = makeStream(60000, 21);
    StatisticsCache cache(noSplitParams());
    for (const Sample& s : stream) cache.splat(s.kind, s.p, s.d, s.sum, s.sumSq, s.cost, s.n);
    cache.rebuild();
    expectMatchesBruteForce(cache, stream);

    // Interior nodes hold the sum of their subtree: the root child of the first sample.
    const Sample& s0 = stream[0];
    BinTotals expected;
    const Vec3 c = kBounds.center();
    for (const Sample& s : stream) {
        const bool sameOctant = s.kind == s0.kind && (s.p.x >= c.x) == (s0.p.x >= c.x) &&
                                (s.p.y >= c.y) == (s0.p.y >= c.y) &&
                                (s.p.z >= c.z) == (s0.p.z >= c.z) &&
                                bruteBin(s.d) == bruteBin(s0.d);
        if (sameOctant) expected.count += s.n, expected.cost += s.cost;
    }
    const BinTotals t = cache.totals(s0.kind, s0.p, s0.d, 1);
    EXPECT_EQ(t.count, expected.count);
    EXPECT_NEAR(t.cost, expected.cost, 1e-9 * expected.cost);
}

TEST(StatisticsCache, ConcurrentSplattingMatchesBruteForce) {
    const std::vector<Sample> stream = makeStream(120000, 33);
    StatisticsCache cache(noSplitParams());
    const int threads = 4;
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            // Interleaved slices: threads hit the same bins at the same time.
            for (size_t i = t; i < stream.size(); i += threads) {
                const Sample& s = stream[i];
                cache.splat(s.kind, s.p, s.d, s.sum, s.sumSq, s.cost, s.n);
            }
        });
    for (auto& th : pool) th.join();
    cache.rebuild();
    expectMatchesBruteForce(cache, stream);
}

TEST(StatisticsCache, AccumulatesAcrossIterations) {
    const std::vector<Sample> stream = makeStream(30000, 41);
    StatisticsCache cache(noSplitParams());
    const size_t half = stream.size() / 2;
    for (size_t i = 0; i < half; ++i) {
        const Sample& s = stream[i];
        cache.splat(s.kind, s.p, s.d, s.sum, s.sumSq, s.cost, s.n);
    }
    cache.rebuild();
    for (size_t i = half; i < stream.size(); ++i) {
        const Sample& s = stream[i];
        cache.splat(s.kind, s.p, s.d, s.sum, s.sumSq, s.cost, s.n);
    }
    cache.rebuild();
    expectMatchesBruteForce(cache, stream);
}

TEST(StatisticsCache, HistoryWeightDecaysEarlierIterations) {
    // Two iterations at one point and bin: with weight w the totals are w * first + second.
    CacheParams params = noSplitParams();
    params.historyWeight = 0.25;
    StatisticsCache cache(params);
    const Vec3 p = kBounds.center(), d(0, 0, 1);
    cache.splat(VertexKind::Surface, p, d, Rgb(4.0f), Rgb(20.0f), 8.0, 2);
    cache.rebuild();
    cache.splat(VertexKind::Surface, p, d, Rgb(1.0f), Rgb(1.0f), 3.0, 1);
    cache.rebuild();
    const BinTotals t = cache.totals(VertexKind::Surface, p, d, 99);
    EXPECT_DOUBLE_EQ(t.count, 0.25 * 2 + 1);
    EXPECT_DOUBLE_EQ(t.sum[1], 0.25 * 4 + 1);
    EXPECT_DOUBLE_EQ(t.sumSq[2], 0.25 * 20 + 1);
    EXPECT_DOUBLE_EQ(t.cost, 0.25 * 8 + 3);
    // A rebuild without new samples decays again: the weights are per iteration.
    cache.rebuild();
    EXPECT_DOUBLE_EQ(cache.totals(VertexKind::Surface, p, d, 99).count, 0.25 * (0.25 * 2 + 1));
}

// Vertices in one bin whose conditional means differ (1 or 9, so the spread of the means has
// variance 16) and whose continuations scatter around them with variance 1. Splitting can only
// reduce the latter: with withinVertexVariance the splitting factor must see 1, not 17.
TEST(StatisticsCache, WithinVertexVarianceExcludesTheSpreadOfVertexMeans) {
    constexpr int kVertices = 5000, kSplit = 4;
    constexpr double kCostPerContinuation = 2.0;
    const Vec3 p = kBounds.center(), d(0, 0, 1);
    for (bool within : {false, true}) {
        CacheParams params = noSplitParams();
        params.withinVertexVariance = within;
        StatisticsCache cache(params);
        Pcg32 rng(77, 3);
        for (int v = 0; v < kVertices; ++v) {
            const double mean = rng.nextFloat() < 0.5f ? 1.0 : 9.0;
            Rgb sum, sumSq;
            for (int k = 0; k < kSplit; ++k) {
                // Box-Muller: a unit normal.
                const double u1 = 1.0 - rng.nextFloat(), u2 = rng.nextFloat();
                const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
                const float value = float(mean + z);
                sum += Rgb(value);
                sumSq += Rgb(value * value);
            }
            cache.splat(VertexKind::Surface, p, d, sum, sumSq, kSplit * kCostPerContinuation,
                        kSplit);
        }
        cache.rebuild();
        const BinEstimate e = cache.lookup(VertexKind::Surface, p, d);
        ASSERT_TRUE(e.valid);
        if (within) {
            // Pooled variance of normals with D = V (n - 1) degrees of freedom: standard
            // error sqrt(2 / D) relative; 4 standard errors.
            const double degrees = double(kVertices) * (kSplit - 1);
            const double expected = 1.0 / kCostPerContinuation;
            EXPECT_NEAR(e.factorS[1], expected, 4.0 * expected * std::sqrt(2.0 / degrees));
        } else {
            // The bin variance: 1 + 16 (mixture of two means 8 apart with equal weights).
            EXPECT_NEAR(e.factorS[1], 17.0 / kCostPerContinuation,
                        0.1 * 17.0 / kCostPerContinuation);
        }
        // factorR is the second moment either way: E[Lr^2] = 1 + (1 + 81) / 2 = 42.
        EXPECT_NEAR(e.factorR[0], 42.0 / kCostPerContinuation, 0.05 * 42.0 / kCostPerContinuation);
    }
}

TEST(StatisticsCache, WithinVertexVarianceNeedsEnoughSplitVertices) {
    // Unsplit vertices carry no within-vertex information: the bin variance is kept.
    CacheParams params = noSplitParams();
    params.withinVertexVariance = true;
    params.minSplitDegrees = 10;
    StatisticsCache cache(params);
    const Vec3 p = kBounds.center(), d(0, 0, 1);
    cache.splat(VertexKind::Surface, p, d, Rgb(1.0f), Rgb(1.0f), 1.0, 1);
    cache.splat(VertexKind::Surface, p, d, Rgb(3.0f), Rgb(9.0f), 1.0, 1);
    // Two split vertices with zero spread among their continuations: 2 degrees, below 10.
    cache.splat(VertexKind::Surface, p, d, Rgb(4.0f), Rgb(8.0f), 2.0, 2);
    cache.splat(VertexKind::Surface, p, d, Rgb(4.0f), Rgb(8.0f), 2.0, 2);
    cache.rebuild();
    // Six continuations: 1, 3, 2, 2, 2, 2 -> mean 2, second moment 26 / 6, variance 1/3.
    EXPECT_NEAR(cache.lookup(VertexKind::Surface, p, d).factorS[0], 1.0 / 3.0, 1e-6);
}

TEST(StatisticsCache, IgnoresEmptyAndNonFiniteSplats) {
    StatisticsCache cache(noSplitParams());
    const Vec3 p = kBounds.center(), d(0, 1, 0);
    cache.splat(VertexKind::Surface, p, d, Rgb(1.0f), Rgb(1.0f), 1.0, 0);
    cache.splat(VertexKind::Surface, p, d, Rgb(NAN), Rgb(1.0f), 1.0, 1);
    cache.splat(VertexKind::Surface, p, d, Rgb(1.0f), Rgb(INFINITY), 1.0, 1);
    cache.rebuild();
    EXPECT_EQ(cache.totals(VertexKind::Surface, p, d, 3).count, 0.0);
}

// Splats `count` unit samples into one bin at `p`.
void fill(StatisticsCache& cache, const Vec3& p, const Vec3& d, int count, float value = 1.0f) {
    for (int i = 0; i < count; ++i)
        cache.splat(VertexKind::Surface, p, d, Rgb(value), Rgb(value * value), 2.0, 1);
}

// The descent starts from a uniform grid at the deepest leaf level (at most
// kMaxGridDepth). Below the grid, and for points outside the bounds or NaN, it must still
// end in a leaf: for points inside, the leaf that contains them.
TEST(StatisticsCache, DescentGridFindsTheLeafContainingThePoint) {
    CacheParams params = noSplitParams();
    params.splitThreshold = 10;
    StatisticsCache cache(params);
    const Vec3 corner = kBounds.lo + kBounds.extent() * 0.013f;
    // Each rebuild splits the corner's leaf once more: depth 3 + 6 = 9, below the grid.
    for (int round = 0; round < 6; ++round) {
        fill(cache, corner, Vec3(1, 0, 0), 20);
        cache.rebuild();
    }
    EXPECT_EQ(cache.leafDepth(VertexKind::Surface, corner), 9);
    const Bounds3 deepest = cache.leafBounds(VertexKind::Surface, corner);
    EXPECT_NEAR(deepest.extent().x, kBounds.extent().x / 512.0f, 1e-6f);

    const Vec3 tolerance = kBounds.extent() * 1e-6f;
    const auto contains = [&](const Bounds3& b, const Vec3& p) {
        return p.x >= b.lo.x - tolerance.x && p.x <= b.hi.x + tolerance.x &&
               p.y >= b.lo.y - tolerance.y && p.y <= b.hi.y + tolerance.y &&
               p.z >= b.lo.z - tolerance.z && p.z <= b.hi.z + tolerance.z;
    };
    Pcg32 rng(11, 3);
    int deepHits = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 u(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        // Half uniform over the bounds, half within 1 % of the extent around the corner.
        const Vec3 p = i % 2 ? kBounds.lo + kBounds.extent() * u
                             : corner + kBounds.extent() * (u - Vec3(0.5f)) * 0.02f;
        for (VertexKind kind : {VertexKind::Surface, VertexKind::Medium}) {
            const Bounds3 b = cache.leafBounds(kind, p);
            ASSERT_TRUE(contains(b, p)) << i << " (" << p.x << ", " << p.y << ", " << p.z << ")";
            if (kind == VertexKind::Surface && cache.leafDepth(kind, p) > 5) ++deepHits;
        }
    }
    EXPECT_GT(deepHits, 100);  // the points below the grid were exercised
    // Outside the bounds: the border leaf nearest along each axis.
    const Bounds3 far = cache.leafBounds(VertexKind::Surface, kBounds.hi + Vec3(5.0f));
    EXPECT_EQ(far.hi.x, kBounds.hi.x);
    EXPECT_EQ(far.hi.y, kBounds.hi.y);
    EXPECT_EQ(far.hi.z, kBounds.hi.z);
    const Bounds3 below = cache.leafBounds(VertexKind::Surface, kBounds.lo - Vec3(5.0f));
    EXPECT_EQ(below.lo.x, kBounds.lo.x);
    // NaN: some leaf, no crash.
    EXPECT_GE(cache.leafDepth(VertexKind::Surface, Vec3(NAN, 0.5f, NAN)), 3);
}

TEST(StatisticsCache, SplitsAtThresholdAndLooksUpDeepestUsable) {
    CacheParams params = noSplitParams();
    params.splitThreshold = 100;
    params.usableThreshold = 200;
    StatisticsCache cache(params);
    // A point in the lowest octant of its 8^3 leaf, so that it lands in child 0 later.
    const Vec3 cell = kBounds.extent() / 8.0f;
    const Vec3 p = kBounds.lo + cell * 2.1f;
    const Vec3 d(0, 0, 1);

    fill(cache, p, d, 99);
    cache.rebuild();
    EXPECT_EQ(cache.leafDepth(VertexKind::Surface, p), 3) << "split below the threshold";

    fill(cache, p, d, 1);  // 100 in the bin: split
    cache.rebuild();
    EXPECT_EQ(cache.leafDepth(VertexKind::Surface, p), 4);
    EXPECT_EQ(cache.leafCount(VertexKind::Surface), 512u + 7u);
    EXPECT_EQ(cache.leafCount(VertexKind::Medium), 512u);
    // Nothing is usable (100 < 200): the root's child is the fallback.
    BinEstimate e = cache.lookup(VertexKind::Surface, p, d);
    EXPECT_EQ(e.depth, 1);
    EXPECT_EQ(e.count, 100.0);

    // 150 more land in the new child; the old leaf (now interior) has 250 >= 200.
    fill(cache, p, d, 150, 3.0f);
    cache.rebuild();
    e = cache.lookup(VertexKind::Surface, p, d);
    EXPECT_EQ(e.depth, 3);
    EXPECT_EQ(e.count, 250.0);
    EXPECT_NEAR(e.mean.r, (100 * 1.0 + 150 * 3.0) / 250.0, 1e-5);
    // The child split as well (150 >= 100); its own 150 are not usable yet.
    EXPECT_EQ(cache.leafDepth(VertexKind::Surface, p), 5);
    fill(cache, p, d, 60, 3.0f);
    cache.rebuild();
    e = cache.lookup(VertexKind::Surface, p, d);
    EXPECT_EQ(e.depth, 4);
    EXPECT_EQ(e.count, 210.0);
    EXPECT_NEAR(e.mean.r, 3.0, 1e-5);
    // Another direction bin in the same nodes is still empty.
    EXPECT_FALSE(cache.lookup(VertexKind::Surface, p, Vec3(0, 0, -1)).valid);
}

// A scene without media never records a medium vertex: its root is not pre-split, and the
// nodes it would take stay free for surface splits under the same cap.
TEST(StatisticsCache, NoMediaLeavesTheMediumRootOneLeaf) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    CacheParams params = noSplitParams();
    params.splitThreshold = 50;
    const size_t surfacePresplit = 1 + 8 + 64 + 512;
    // Room for the surface pre-split and the medium root, plus 585 nodes.
    params.memoryCapBytes =
        StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(1) +
        (surfacePresplit + 1 + 585) * StatisticsCache::nodeBytes(false, false, 1);
    params.mediumVertices = false;
    StatisticsCache cache(params);
    EXPECT_EQ(cache.leafCount(VertexKind::Surface), 512u);
    EXPECT_EQ(cache.leafCount(VertexKind::Medium), 1u);
    EXPECT_EQ(cache.nodeCount(), surfacePresplit + 1);
    // 73 busy surface leaves split (8 nodes each, 584 in all): the cap that held a medium
    // pre-split now holds them.
    const Vec3 cell = kBounds.extent() / 8.0f;
    std::vector<Vec3> points;
    for (int i = 0; i < 73; ++i) {
        points.push_back(kBounds.lo + cell * Vec3(0.5f + float(i % 8), 0.5f + float((i / 8) % 8),
                                                  0.5f + float(i / 64)));
        fill(cache, points.back(), Vec3(1, 0, 0), 60);
    }
    cache.rebuild();
    EXPECT_EQ(cache.nodeCount(), surfacePresplit + 1 + 73 * 8);
    EXPECT_LE(cache.memoryBytes(), params.memoryCapBytes);
    for (const Vec3& p : points) EXPECT_EQ(cache.leafDepth(VertexKind::Surface, p), 4);
    // With media the same cap is full after the pre-split: no leaf splits.
    params.mediumVertices = true;
    StatisticsCache withMedia(params);
    for (const Vec3& p : points) fill(withMedia, p, Vec3(1, 0, 0), 60);
    withMedia.rebuild();
    EXPECT_EQ(withMedia.nodeCount(), 2 * surfacePresplit);
}

TEST(StatisticsCache, MemoryCapStopsSplitting) {
    // The cap reserves every render thread's splat bins: two threads here.
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    CacheParams params = noSplitParams();
    params.splitThreshold = 50;
    const size_t presplitNodes = 2 * (1 + 8 + 64 + 512);
    params.memoryCapBytes = StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(2) +
                            (presplitNodes + 3 * 8) * StatisticsCache::nodeBytes(false, false, 2);
    StatisticsCache cache(params);
    ASSERT_EQ(cache.threads(), 2);
    const Vec3 cell = kBounds.extent() / 8.0f;
    // Ten leaves above the threshold, leaf i with 60 + 10 i samples.
    std::vector<Vec3> points;
    for (int i = 0; i < 10; ++i) {
        points.push_back(kBounds.lo + cell * Vec3(0.5f + float(i % 8), 0.5f + float(i / 8), 0.5f));
        fill(cache, points.back(), Vec3(1, 0, 0), 60 + 10 * i);
    }
    cache.rebuild();
    EXPECT_EQ(cache.nodeCount(), presplitNodes + 24);
    EXPECT_LE(cache.memoryBytes(), params.memoryCapBytes);
    // The three busiest leaves got the memory.
    for (int i = 0; i < 10; ++i)
        EXPECT_EQ(cache.leafDepth(VertexKind::Surface, points[i]), i >= 7 ? 4 : 3) << i;
    for (int i = 0; i < 10; ++i) fill(cache, points[i], Vec3(1, 0, 0), 500);
    cache.rebuild();
    EXPECT_EQ(cache.nodeCount(), presplitNodes + 24);
    EXPECT_LE(cache.memoryBytes(), params.memoryCapBytes);
}

// A tree that grows a few nodes per rebuild up to the cap: the splat bins grow with it, and
// must be allocated to size (a vector's geometric growth would take up to twice what the
// cap reserved for them).
TEST(StatisticsCache, GrowingTreeStaysWithinTheCap) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    CacheParams params = noSplitParams();
    params.splitThreshold = 50;
    const size_t presplitNodes = 2 * (1 + 8 + 64 + 512);
    params.memoryCapBytes = StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(1) +
                            (presplitNodes + 10 * 8) * StatisticsCache::nodeBytes(false, false, 1);
    StatisticsCache cache(params);
    const Vec3 cell = kBounds.extent() / 8.0f;
    for (int round = 0; round < 12; ++round) {
        // One leaf over the threshold per round: the tree grows by 8 nodes each time.
        const Vec3 p =
            kBounds.lo + cell * Vec3(0.5f + float(round % 8), 0.5f + float(round / 8), 0.5f);
        fill(cache, p, Vec3(1, 0, 0), 60);
        cache.rebuild();
        EXPECT_LE(cache.memoryBytes(), params.memoryCapBytes) << "round " << round;
    }
    EXPECT_EQ(cache.nodeCount(), presplitNodes + 10 * 8);
}

// A cap below the uniform pre-split leaves out the levels it cannot hold, so the cache is
// within the cap from its first pass; a cap below the bare roots is an input error.
TEST(StatisticsCache, ACapBelowThePreSplitGridPreSplitsFewerLevels) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    CacheParams params = noSplitParams();
    const size_t node = StatisticsCache::nodeBytes(false, false, 2);
    const size_t fixed = StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(2);
    // Room for the roots and one level of both kinds (18 nodes), not for the second (146).
    params.memoryCapBytes = fixed + 100 * node;
    StatisticsCache oneLevel(params);
    EXPECT_EQ(oneLevel.params().presplitDepth, 1);
    EXPECT_EQ(oneLevel.leafCount(VertexKind::Surface), 8u);
    EXPECT_EQ(oneLevel.leafCount(VertexKind::Medium), 8u);
    EXPECT_LE(oneLevel.memoryBytes(), params.memoryCapBytes);
    // Exactly the full pre-split's 1170 nodes: all three levels.
    params.memoryCapBytes = fixed + 1170 * node;
    StatisticsCache full(params);
    EXPECT_EQ(full.params().presplitDepth, 3);
    EXPECT_EQ(full.nodeCount(), 1170u);
    params.memoryCapBytes = fixed + 1169 * node;
    EXPECT_EQ(StatisticsCache(params).params().presplitDepth, 2);
    // Below the two roots nothing can hold.
    params.memoryCapBytes = fixed + node;
    try {
        StatisticsCache tooSmall(params);
        ADD_FAILURE() << "a cap below the roots was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--memory-cap"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("minimum"), std::string::npos) << e.what();
    }
}

namespace {
// Two processes, the other of which runs `otherThreads` render threads.
class TwoProcesses final : public ProcessGroup {
public:
    explicit TwoProcesses(double otherThreads) : other_(otherThreads) {}
    int rank() const override { return 0; }
    int size() const override { return 2; }
    void sum(std::span<double>) const override {}
    void maximum(std::span<double> values) const override {
        for (double& v : values) v = std::max(v, other_);
    }
    void broadcast(std::span<double>) const override {}
    std::vector<double> gather(std::span<const double> values) const override {
        return {values.begin(), values.end()};
    }

private:
    double other_;
};
}  // namespace

// Processes agree on the most threads any of them runs; the splat bins of the extra threads
// leave room for fewer pre-split levels, and every process must start from that tree.
TEST(StatisticsCache, SharingWithMoreThreadsRedoesThePreSplitWithinTheCap) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    CacheParams params = noSplitParams();
    // The full pre-split fits with one thread's splat bins, not with eight threads'.
    params.memoryCapBytes = StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(1) +
                            1170 * StatisticsCache::nodeBytes(false, false, 1);
    StatisticsCache cache(params);
    ASSERT_EQ(cache.params().presplitDepth, 3);
    const TwoProcesses group(8);
    cache.shareWith(&group);
    EXPECT_EQ(cache.threads(), 8);
    EXPECT_EQ(cache.params().presplitDepth, 2);
    EXPECT_EQ(cache.nodeCount(), 2u * (1 + 8 + 64));
    EXPECT_LE(cache.bytesFor(cache.nodeCount()), params.memoryCapBytes);
}

TEST(StatisticsCache, DefaultCapAllowsThousandsOfNodes) {
    CacheParams params;
    params.bounds = kBounds;
    StatisticsCache cache(params);
    EXPECT_LE(cache.memoryBytes(), params.memoryCapBytes);
    EXPECT_GT(params.memoryCapBytes / StatisticsCache::nodeBytes(), 4 * cache.nodeCount());
}

TEST(StatisticsCache, InvalidBoundsFallBackToUnitCube) {
    CacheParams params = noSplitParams();
    params.bounds = Bounds3{};
    StatisticsCache cache(params);
    cache.splat(VertexKind::Surface, Vec3(0.1f), Vec3(0, 0, 1), Rgb(1.0f), Rgb(1.0f), 1, 1);
    cache.splat(VertexKind::Surface, Vec3(100.0f), Vec3(0, 0, 1), Rgb(1.0f), Rgb(1.0f), 1, 1);
    cache.rebuild();
    EXPECT_EQ(cache.totals(VertexKind::Surface, Vec3(0.1f), Vec3(0, 0, 1), 3).count, 1.0);
    // Points outside the bounds go to the nearest leaf.
    EXPECT_EQ(cache.totals(VertexKind::Surface, Vec3(0.99f), Vec3(0, 0, 1), 3).count, 1.0);
}

// Bins at resolution r: u = (z + 1) / 2, v = atan2 / (2 pi), bin = r int(r u) + int(r v).
int bruteBinAt(const Vec3& d, int r) {
    const double u = (d.z + 1.0) / 2.0;
    double v = std::atan2(double(d.y), double(d.x)) / (2 * M_PI);
    if (v < 0) v += 1;
    return std::min(int(u * r), r - 1) * r + std::min(int(v * r), r - 1);
}

TEST(StatisticsCache, CoarserDirectionBinsAreEqualAreaAndMatchTheFormula) {
    for (int r : {1, 2}) {
        SCOPED_TRACE("resolution " + std::to_string(r));
        Pcg32 rng(7, uint64_t(r));
        std::vector<double> counts(size_t(r * r), 0.0);
        const int n = 80000;
        for (int i = 0; i < n; ++i) {
            const Vec3 d = squareToUniformSphere(rng.next2D());
            const int bin = StatisticsCache::directionBin(d, r);
            ASSERT_EQ(bin, bruteBinAt(d, r));
            counts[size_t(bin)] += 1;
        }
        if (r == 1) {
            EXPECT_EQ(counts[0], n);
            continue;
        }
        const test::ChiSquareResult c =
            test::chiSquareTest(counts, std::vector<double>(counts.size(), n / double(r * r)));
        EXPECT_GT(c.pValue, 1e-4) << c.message;
    }
}

// A medium vertex's bins at its phase function's resolution: an isotropic medium pools
// every arriving direction into one bin, and the splat and the lookup agree on it.
TEST(StatisticsCache, OneBinPoolsEveryDirectionOfAMediumVertex) {
    StatisticsCache cache(noSplitParams());
    const Vec3 p = kBounds.center();
    Pcg32 rng(3, 3);
    for (int i = 0; i < 1000; ++i)
        cache.splat(VertexKind::Medium, p, squareToUniformSphere(rng.next2D()), Rgb(1), Rgb(1), 2,
                    1, /*resolution=*/1);
    cache.rebuild();
    for (const Vec3& d : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)}) {
        EXPECT_EQ(cache.totals(VertexKind::Medium, p, d, 3, 1).count, 1000);
        EXPECT_TRUE(cache.lookup(VertexKind::Medium, p, d, 1).valid);
        // The same point and direction at the surface resolution is another bin, empty
        // unless it is bin 0.
        if (StatisticsCache::directionBin(d) != 0) {
            EXPECT_FALSE(cache.lookup(VertexKind::Medium, p, d).valid);
        }
    }
    // Kinds never mix: the surface tree saw nothing.
    EXPECT_FALSE(cache.lookup(VertexKind::Surface, p, Vec3(0, 0, 1), 1).valid);
}

// The medium root covers the media, not the scene: a small cloud in a large scene gets
// cells of its own, and surface vertices keep the scene's octree.
TEST(StatisticsCache, TheMediumRootCoversTheMediaBounds) {
    CacheParams params = noSplitParams();
    const Bounds3 cloud{Vec3(0.0f, 0.25f, 2.5f), Vec3(0.5f, 0.5f, 3.0f)};
    params.mediumBounds = cloud;
    StatisticsCache cache(params);
    EXPECT_EQ(cache.rootBounds(VertexKind::Medium).lo, cloud.lo);
    EXPECT_EQ(cache.rootBounds(VertexKind::Medium).hi, cloud.hi);
    EXPECT_EQ(cache.rootBounds(VertexKind::Surface).lo, kBounds.lo);
    const Vec3 inside = cloud.lo + cloud.extent() * Vec3(0.3f, 0.6f, 0.9f);
    const Bounds3 leaf = cache.leafBounds(VertexKind::Medium, inside);
    EXPECT_TRUE(leaf.contains(inside));
    for (int a = 0; a < 3; ++a) EXPECT_FLOAT_EQ(leaf.extent()[a], cloud.extent()[a] / 8);
    EXPECT_FLOAT_EQ(cache.leafBounds(VertexKind::Surface, inside).extent().x,
                    kBounds.extent().x / 8);
    // Without media bounds the medium root takes the scene's.
    StatisticsCache plain(noSplitParams());
    EXPECT_EQ(plain.rootBounds(VertexKind::Medium).hi, kBounds.hi);
}

// Adaptive pooling (rrs/direction_pooling.h). Two leaves of one depth-2 node, 16 x 50
// samples of every direction at each per iteration: their pooled estimates are usable
// from the first rebuild (usable threshold 600), their bins not for 12 iterations, so the
// bins decide from the coarser nodes, which mix the two leaves.
struct PoolingScene {
    static constexpr int kPerBin = 50;
    Vec3 a, b;  // in the lowest and the highest leaf of one depth-2 node
    PoolingScene() {
        const Vec3 cell = kBounds.extent() / 8.0f;
        a = kBounds.lo + cell * 0.5f;
        b = kBounds.lo + cell * 1.5f;
    }
    static CacheParams params() {
        CacheParams p = noSplitParams();
        p.usableThreshold = 600;
        p.adaptiveMediumPooling = true;
        return p;
    }
    // One direction per bin (the centre of its cell) at a point, with Lr = value(d).
    template <class Value>
    static void splatAllDirections(StatisticsCache& cache, VertexKind kind, const Vec3& p,
                                   Value value) {
        for (int bin = 0; bin < StatisticsCache::kBinCount; ++bin) {
            const float z = -1.0f + 2.0f * (float(bin / 4) + 0.5f) / 4.0f;
            const float phi = 2.0f * float(M_PI) * (float(bin % 4) + 0.5f) / 4.0f;
            const float r = std::sqrt(1.0f - z * z);
            const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
            const float v = value(d);
            for (int i = 0; i < kPerBin; ++i) cache.splat(kind, p, d, Rgb(v), Rgb(v * v), 1.0, 1);
        }
    }
};

// Where the radiance varies in space but not with direction, the pooled estimate of a
// leaf predicts its samples and the coarser bins do not: the leaf pools and decides from
// its own samples. Surface nodes never pool.
TEST(StatisticsCache, AdaptivePoolingFollowsSpaceWhenDirectionsCarryNothing) {
    const PoolingScene scene;
    StatisticsCache cache(PoolingScene::params());
    for (int iteration = 0; iteration < 4; ++iteration) {
        for (VertexKind kind : {VertexKind::Medium, VertexKind::Surface}) {
            PoolingScene::splatAllDirections(cache, kind, scene.a,
                                             [](const Vec3&) { return 1.0f; });
            PoolingScene::splatAllDirections(cache, kind, scene.b,
                                             [](const Vec3&) { return 10.0f; });
        }
        cache.rebuild();
    }
    // Leaves a and b pool, of the 512 leaves' bins.
    EXPECT_DOUBLE_EQ(cache.pooledMediumBinFraction(), 2.0 / 512.0);
    for (const Vec3& d : {Vec3(0, 0, 1), Vec3(0.6f, -0.8f, 0)}) {
        const BinEstimate a = cache.lookup(VertexKind::Medium, scene.a, d);
        EXPECT_EQ(a.depth, 3);
        EXPECT_EQ(a.count, 4.0 * 16 * PoolingScene::kPerBin);
        EXPECT_NEAR(a.factorR.r, 1.0, 1e-5);  // E[Lr^2] / cost of leaf a alone
        EXPECT_NEAR(cache.lookup(VertexKind::Medium, scene.b, d).factorR.r, 100.0, 1e-3);
        // The same samples at surfaces: the bins of the coarser node that mixes the leaves.
        const BinEstimate surface = cache.lookup(VertexKind::Surface, scene.a, d);
        EXPECT_LT(surface.depth, 3);
        EXPECT_NEAR(surface.factorR.r, (1.0 + 100.0) / 2.0, 1e-3);
    }
}

// Where the radiance follows the direction and not the position, the coarser nodes' bins
// predict the samples and the pooled estimate does not: the leaves keep the bins.
TEST(StatisticsCache, AdaptivePoolingKeepsBinsThatCarryTheDirection) {
    const PoolingScene scene;
    StatisticsCache cache(PoolingScene::params());
    const auto byDirection = [](const Vec3& d) { return d.z > 0 ? 1.0f : 10.0f; };
    for (int iteration = 0; iteration < 4; ++iteration) {
        PoolingScene::splatAllDirections(cache, VertexKind::Medium, scene.a, byDirection);
        PoolingScene::splatAllDirections(cache, VertexKind::Medium, scene.b, byDirection);
        cache.rebuild();
    }
    EXPECT_EQ(cache.pooledMediumBinFraction(), 0.0);
    for (const Vec3& p : {scene.a, scene.b}) {
        EXPECT_NEAR(cache.lookup(VertexKind::Medium, p, Vec3(0, 0, 1)).factorR.r, 1.0, 1e-5);
        EXPECT_NEAR(cache.lookup(VertexKind::Medium, p, Vec3(0, 0, -1)).factorR.r, 100.0, 1e-3);
    }
}

// Without adaptive pooling a medium node never pools, and the cache counts no pooling state.
TEST(StatisticsCache, WithoutAdaptivePoolingMediumBinsDecideAlone) {
    const PoolingScene scene;
    CacheParams params = PoolingScene::params();
    params.adaptiveMediumPooling = false;
    StatisticsCache cache(params);
    for (int iteration = 0; iteration < 4; ++iteration) {
        PoolingScene::splatAllDirections(cache, VertexKind::Medium, scene.a,
                                         [](const Vec3&) { return 1.0f; });
        PoolingScene::splatAllDirections(cache, VertexKind::Medium, scene.b,
                                         [](const Vec3&) { return 10.0f; });
        cache.rebuild();
    }
    EXPECT_EQ(cache.pooledMediumBinFraction(), 0.0);
    EXPECT_NEAR(cache.lookup(VertexKind::Medium, scene.a, Vec3(0, 0, 1)).factorR.r, 50.5, 1e-3);
    EXPECT_LT(StatisticsCache::nodeBytes(false, false, 1, false),
              StatisticsCache::nodeBytes(false, false, 1, true));
}

// Early use (CacheParams::earlyUseMinSamples): a bin below the usable count decides from
// its own samples once it holds the minimum and its estimate predicted its next samples
// better than the coarser one. The two leaves of PoolingScene at surfaces, 50 samples per
// bin and iteration, a usable count no bin reaches, and a minimum of 100.
CacheParams earlyUseParams() {
    CacheParams p = noSplitParams();
    p.usableThreshold = 1000000;
    p.earlyUseMinSamples = 100;
    return p;
}

// The same samples at surface and at medium vertices.
void splatLeaves(StatisticsCache& cache, const PoolingScene& scene, float a, float b) {
    for (VertexKind kind : {VertexKind::Surface, VertexKind::Medium}) {
        PoolingScene::splatAllDirections(cache, kind, scene.a, [a](const Vec3&) { return a; });
        PoolingScene::splatAllDirections(cache, kind, scene.b, [b](const Vec3&) { return b; });
    }
}

// Leaves of E[Lr^2] 1 and 100: the coarser nodes mix them (50.5), which predicts neither.
// Each surface leaf is used from the rebuild after the one at which it first held the minimum
// (there it made its first prediction), not before.
TEST(StatisticsCache, EarlyUseTakesABinThatPredictsItsSamplesBetter) {
    const PoolingScene scene;
    StatisticsCache cache(earlyUseParams());
    const Vec3 d(0, 0, 1);
    splatLeaves(cache, scene, 1.0f, 10.0f);
    cache.rebuild();  // 50 samples a bin: below the minimum
    EXPECT_EQ(cache.lookup(VertexKind::Surface, scene.a, d).depth, 1);
    splatLeaves(cache, scene, 1.0f, 10.0f);
    cache.rebuild();  // 100: the leaves predict, nothing scored yet
    EXPECT_EQ(cache.lookup(VertexKind::Surface, scene.a, d).depth, 1);
    EXPECT_NEAR(cache.lookup(VertexKind::Surface, scene.a, d).factorR.r, 50.5, 1e-3);
    splatLeaves(cache, scene, 1.0f, 10.0f);
    cache.rebuild();  // scored: the leaves predicted their samples exactly
    for (const Vec3& dir : {d, Vec3(0.6f, -0.8f, 0)}) {
        const BinEstimate a = cache.lookup(VertexKind::Surface, scene.a, dir);
        EXPECT_EQ(a.depth, 3);
        EXPECT_NEAR(a.factorR.r, 1.0, 1e-5);
        EXPECT_NEAR(cache.lookup(VertexKind::Surface, scene.b, dir).factorR.r, 100.0, 1e-3);
        // Medium bins keep the count (CacheParams::earlyUseMinSamples says why).
        EXPECT_EQ(cache.lookup(VertexKind::Medium, scene.a, dir).depth, 1);
    }
    // Without early use the same samples decide from the root's child.
    CacheParams countOnly = earlyUseParams();
    countOnly.earlyUseMinSamples = 0;
    StatisticsCache byCount(countOnly);
    for (int iteration = 0; iteration < 3; ++iteration) {
        splatLeaves(byCount, scene, 1.0f, 10.0f);
        byCount.rebuild();
    }
    EXPECT_EQ(byCount.lookup(VertexKind::Surface, scene.a, d).depth, 1);
    EXPECT_LT(StatisticsCache::nodeBytes(false, false, 1, false, false),
              StatisticsCache::nodeBytes(false, false, 1, false, true));
}

// Where a leaf's samples are what the coarser node predicts already, its own estimate is
// no better: the coarser node keeps deciding.
TEST(StatisticsCache, EarlyUseKeepsTheCoarserNodeWhereTheBinAddsNothing) {
    const PoolingScene scene;
    StatisticsCache cache(earlyUseParams());
    for (int iteration = 0; iteration < 5; ++iteration) {
        splatLeaves(cache, scene, 3.0f, 3.0f);
        cache.rebuild();
    }
    const BinEstimate a = cache.lookup(VertexKind::Surface, scene.a, Vec3(0, 0, 1));
    EXPECT_EQ(a.depth, 1);
    EXPECT_NEAR(a.factorR.r, 9.0, 1e-4);
}

// A heavy tail in a family: the eight leaves of one depth-2 node share the same radiance,
// 50 samples of Lr = 1 a bin and iteration plus, now and then, one of Lr = 20 (a rare path
// to a bright light). Each iteration one leaf meets it, in turn, so after six iterations
// two leaves have never met it: alone, each of them scored its dark estimate (E[Lr^2] = 1)
// the better predictor of its next samples, and would decide from it. Early use pools the
// score over the family (StatisticsCache::resolve), whose samples meet the tail every
// iteration: the coarser estimate, which holds it, keeps deciding for every leaf.
TEST(StatisticsCache, EarlyUseIsNotFooledByATailEachBinMissesAlone) {
    const Vec3 cell = kBounds.extent() / 8.0f;
    std::vector<Vec3> leaves;
    for (int i = 0; i < 8; ++i)
        leaves.push_back(kBounds.lo + cell * Vec3(0.5f + float(i & 1), 0.5f + float((i >> 1) & 1),
                                                  0.5f + float((i >> 2) & 1)));
    const Vec3 d(0, 0, 1);
    StatisticsCache cache(earlyUseParams());
    for (int iteration = 0; iteration < 6; ++iteration) {
        for (int leaf = 0; leaf < 8; ++leaf) {
            for (int i = 0; i < 50; ++i)
                cache.splat(VertexKind::Surface, leaves[leaf], d, Rgb(1), Rgb(1), 1.0, 1);
            if (leaf == iteration)
                cache.splat(VertexKind::Surface, leaves[leaf], d, Rgb(20), Rgb(400), 1.0, 1);
        }
        cache.rebuild();
    }
    // Alone, the two leaves that never met the tail score their own estimate better (what
    // a per-bin rule would follow), and the one that met it last scores the coarser one.
    EXPECT_GT(cache.earlyUseScore(leaves[6], d), 0.0);
    EXPECT_GT(cache.earlyUseScore(leaves[7], d), 0.0);
    EXPECT_LT(cache.earlyUseScore(leaves[5], d), 0.0);
    for (int leaf = 0; leaf < 8; ++leaf) {
        const BinEstimate e = cache.lookup(VertexKind::Surface, leaves[leaf], d);
        EXPECT_EQ(e.depth, 1) << "leaf " << leaf;
        EXPECT_GT(e.factorR.r, 1.5) << "leaf " << leaf;  // (2400 + 6 x 400) / 2406 = 2.0
    }
}

// The memory the cache reports counts the render threads' splat bins once they exist.
TEST(StatisticsCache, MemoryCountsTheThreadsSplatBins) {
    StatisticsCache cache(noSplitParams());
    const size_t before = cache.memoryBytes();
    cache.splat(VertexKind::Surface, kBounds.center(), Vec3(0, 0, 1), Rgb(1), Rgb(1), 1, 1);
    cache.rebuild();  // drains this thread's log into its bins
    EXPECT_GE(cache.memoryBytes(),
              before + cache.nodeCount() * StatisticsCache::threadBinBytes(false));
}

}  // namespace
}  // namespace ears
