#include "rrs/statistics_cache.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace ears {

namespace {

// rebuild() runs between passes, with the render threads idle: its flat loops use them.
template <class F>
void parallelFor(size_t count, F&& f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) f(i);
                      });
}

// Decision factors are stored as floats; a huge ratio (e.g. a zero cost) must not become
// inf, so that products with a zero prefix weight stay defined.
float toFiniteFloat(double v) { return static_cast<float>(std::min(v, double(FLT_MAX))); }

// Grows `v` to `size` elements allocating exactly that many: a plain resize may double the
// capacity, and the per-thread splat bins would then hold up to twice what the memory cap
// reserved for them.
template <class V>
void growExactly(V& v, size_t size) {
    if (v.size() >= size) return;
    if (v.capacity() < size) v.reserve(size);
    v.resize(size);
}

// A continuation traces at least one ray; a recorded cost below this is treated as this.
constexpr double kMinMeanCost = 1e-6;

BinEstimate deriveEstimate(const BinTotals& t, const SplitTotals* split, int depth,
                           const CacheParams& params) {
    BinEstimate e;
    e.depth = depth;
    e.count = t.count;
    if (!(t.count > 0)) return e;
    e.valid = true;
    const double meanCost = std::max(t.cost / t.count, kMinMeanCost);
    e.meanCost = toFiniteFloat(meanCost);
    const bool useWithin = split && split->degrees >= params.minSplitDegrees;
    for (int c = 0; c < 3; ++c) {
        const double mean = t.sum[c] / t.count;
        const double second = t.sumSq[c] / t.count;
        e.mean[c] = toFiniteFloat(mean);
        e.factorR[c] = toFiniteFloat(std::max(second, 0.0) / meanCost);
        double variance = std::max(second - mean * mean, 0.0);
        if (useWithin)
            variance = std::min(variance, std::max(split->withinSq[c] / split->degrees, 0.0));
        e.factorS[c] = toFiniteFloat(variance / meanCost);
    }
    return e;
}

}  // namespace

namespace {
bool usable(const Bounds3& b) { return b.valid() && isFinite(b.lo) && isFinite(b.hi); }

// E[Lr^2] of an estimate, the mean over the colour channels (what a pooling score compares).
float secondMomentOf(const BinEstimate& e) {
    if (!e.valid) return NAN;
    return (e.factorR[0] + e.factorR[1] + e.factorR[2]) / 3.0f * e.meanCost;
}
}  // namespace

StatisticsCache::StatisticsCache(const CacheParams& params) : params_(params) {
    Bounds3 bounds = params.bounds;
    if (!usable(bounds)) bounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    params_.bounds = bounds;
    if (!usable(params_.mediumBounds)) params_.mediumBounds = bounds;
    kindBounds_[size_t(root(VertexKind::Surface))] = params_.bounds;
    kindBounds_[size_t(root(VertexKind::Medium))] = params_.mediumBounds;
    // Every render thread keeps its own splat bins, which the memory cap counts.
    threads_ = std::max<int>(
        1, int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    requestedPresplitDepth_ = params_.presplitDepth;
    buildInitialTree();
}

void StatisticsCache::buildInitialTree() {
    const size_t minimum = bytesFor(kKindCount);
    if (minimum > params_.memoryCapBytes) {
        std::ostringstream message;
        message.setf(std::ios::fixed);
        message.precision(2);
        message << "--memory-cap of " << double(params_.memoryCapBytes) / double(1 << 20)
                << " MiB is below the statistics cache's minimum of "
                << double(minimum) / double(1 << 20) << " MiB (its two roots, the descent grid "
                << "and the splat logs of " << threads_ << " render threads)";
        throw InputError(message.str());
    }
    // Everything sized by the node count starts again, memory released, so that what a
    // larger earlier tree allocated is not kept outside the cap.
    decltype(nodes_)().swap(nodes_);
    decltype(tree_)().swap(tree_);
    threadBins_.clear();
    decltype(splitTraining_)().swap(splitTraining_);
    decltype(splitTotals_)().swap(splitTotals_);
    decltype(derived_)().swap(derived_);
    decltype(resolved_)().swap(resolved_);
    decltype(decisions_)().swap(decisions_);
    decltype(pooling_)().swap(pooling_);
    decltype(earlyUse_)().swap(earlyUse_);
    decltype(pooledEstimates_)().swap(pooledEstimates_);
    for (int k = 0; k < kKindCount; ++k) {
        if (params_.adaptiveMediumPooling) pooling_.push_back(PoolingState::fresh(false));
        nodes_.emplace_back();
        nodes_.back().bounds = kindBounds_[size_t(k)];
        tree_.push_back({kindBounds_[size_t(k)].center(), -1});
    }
    // Uniform pre-split: breadth-first so that leaves of one level are contiguous. A level
    // that would not fit under the cap is left out, so the cap holds from the start.
    int level = 0;
    for (; level < requestedPresplitDepth_; ++level) {
        std::vector<int> leaves;
        for (int k = 0; k < kKindCount; ++k)
            if (params_.mediumVertices || k != root(VertexKind::Medium)) collectLeaves(k, leaves);
        if (bytesFor(nodes_.size() + 8 * leaves.size()) > params_.memoryCapBytes) break;
        tree_.reserve(tree_.size() + 8 * leaves.size());
        if (params_.adaptiveMediumPooling) pooling_.reserve(pooling_.size() + 8 * leaves.size());
        for (int leaf : leaves) split(leaf);
    }
    params_.presplitDepth = level;
    rebuild();
}

void StatisticsCache::buildGrid() {
    int deepest = 0;
    std::vector<int> leaves;
    for (int k = 0; k < kKindCount; ++k) collectLeaves(k, leaves);
    for (int leaf : leaves) deepest = std::max(deepest, nodes_[leaf].depth);
    gridDepth_ = std::min(deepest, kMaxGridDepth);
    gridResolution_ = 1 << gridDepth_;
    gridCells_ = size_t(gridResolution_) * size_t(gridResolution_) * size_t(gridResolution_);
    const size_t cells = gridCells_;
    grid_.assign(kKindCount * cells, 0);
    const auto scale = [&](float e) { return e > 0 ? float(gridResolution_) / e : 0.0f; };
    for (int k = 0; k < kKindCount; ++k) {
        const Bounds3& bounds = kindBounds_[size_t(k)];
        const Vec3 extent = bounds.extent();
        gridScale_[size_t(k)] = Vec3(scale(extent.x), scale(extent.y), scale(extent.z));
        const Vec3 cellSize(extent.x / float(gridResolution_), extent.y / float(gridResolution_),
                            extent.z / float(gridResolution_));
        parallelFor(size_t(gridResolution_), [&](size_t zIndex) {
            const int z = int(zIndex);
            for (int y = 0; y < gridResolution_; ++y)
                for (int x = 0; x < gridResolution_; ++x) {
                    const Vec3 center = bounds.lo + Vec3((float(x) + 0.5f) * cellSize.x,
                                                         (float(y) + 0.5f) * cellSize.y,
                                                         (float(z) + 0.5f) * cellSize.z);
                    int node = root(VertexKind(k));
                    while (tree_[node].firstChild >= 0 && nodes_[node].depth < gridDepth_)
                        node = tree_[node].firstChild + childIndex(node, center);
                    // A cell inside one leaf names the leaf itself, so most lookups read
                    // no tree node at all.
                    grid_[size_t(k) * cells +
                          size_t((z * gridResolution_ + y) * gridResolution_ + x)] =
                        tree_[node].firstChild < 0 ? node : ~node;
                }
        });
    }
}

void StatisticsCache::splat(VertexKind kind, const Vec3& position, const Vec3& direction,
                            const Rgb& sum, const Rgb& sumSq, double cost, int n, int resolution) {
    if (n <= 0) return;
    // A non-finite sample would poison the bin for the rest of the render.
    if (!sum.isFinite() || !sumSq.isFinite() || !std::isfinite(cost)) return;
    splatAt(slotOf(kind, position, direction, resolution), sum, sumSq, cost, n);
}

void StatisticsCache::drain(ThreadSplats& splats) const {
    const size_t size = nodes_.size() * kBinCount;
    growExactly(splats.bins, size);
    const bool within = params_.withinVertexVariance;
    if (within) growExactly(splats.splitBins, size);
    // The adds are independent; prefetching a few splats ahead keeps several of their
    // cache misses in flight.
    constexpr size_t kAhead = 8;
    const size_t count = splats.pending.size();
    for (size_t i = 0; i < count; ++i) {
        if (i + kAhead < count) {
            const PendingSplat& ahead = splats.pending[i + kAhead];
            __builtin_prefetch(&splats.bins[ahead.slot], 1);
            if (within && ahead.n >= 2) __builtin_prefetch(&splats.splitBins[ahead.slot], 1);
        }
        const PendingSplat& p = splats.pending[i];
        BinTotals& bin = splats.bins[p.slot];
        bin.count += double(p.n);
        for (int c = 0; c < 3; ++c) {
            bin.sum[c] += double(p.sum[c]);
            bin.sumSq[c] += double(p.sumSq[c]);
        }
        bin.cost += p.cost;
        if (within && p.n >= 2) {
            SplitTotals& split = splats.splitBins[p.slot];
            split.degrees += double(p.n - 1);
            for (int c = 0; c < 3; ++c) {
                const double sum = double(p.sum[c]);
                split.withinSq[c] += std::max(double(p.sumSq[c]) - sum * sum / double(p.n), 0.0);
            }
        }
    }
    splats.pending.clear();
}

void StatisticsCache::flushThreadBins() {
    if (params_.historyWeight != 1.0) {
        for (Node& node : nodes_)
            for (BinTotals& t : node.training) t.scale(params_.historyWeight);
        for (SplitTotals& t : splitTraining_) t.scale(params_.historyWeight);
    }
    if (group_ && group_->distributed()) {
        poolThreadBins();
        return;
    }
    for (ThreadSplats& splats : threadBins_) {
        drain(splats);
        parallelFor(splats.bins.size(), [&](size_t i) {
            BinTotals& b = splats.bins[i];
            if (b.count == 0) return;
            nodes_[i / kBinCount].training[i % kBinCount].add(b);
            b = BinTotals{};
        });
        parallelFor(splats.splitBins.size(), [&](size_t i) {
            splitTraining_[i].add(splats.splitBins[i]);
            splats.splitBins[i] = SplitTotals{};
        });
    }
}

namespace {
constexpr size_t kBinValues = 8;    // BinTotals: count, sum[3], sumSq[3], cost
constexpr size_t kSplitValues = 4;  // SplitTotals: degrees, withinSq[3]
}  // namespace

void StatisticsCache::shareWith(const ProcessGroup* group) {
    if (group == group_) return;  // two policies sharing this cache each pass it on
    if (!group || !group->distributed()) {
        group_ = group;
        return;
    }
    double threads[] = {double(threads_)};
    group->maximum(threads);
    threads_ = int(threads[0]);
    // More threads' splat bins within the same cap may leave room for fewer pre-split
    // levels, and every process must start from the same tree: all of them build it again
    // (nothing has been splatted yet), before group_ is set, so that the rebuild inside
    // stays local.
    buildInitialTree();
    group_ = group;
}

size_t StatisticsCache::exchangeBytes() const {
    const size_t perBin = kBinValues + (params_.withinVertexVariance ? kSplitValues : 0);
    return nodes_.size() * kBinCount * perBin * sizeof(double);
}

void StatisticsCache::poolThreadBins() {
    // Every process has the same tree (the same rebuilds from the same pooled totals), so
    // slot i means the same node and bin everywhere and one element-wise sum pools them.
    // Checked, because a mismatch would make the sum below combine unrelated bins (or
    // fail inside MPI): every process must hold as many nodes.
    double nodes[] = {double(nodes_.size()), -double(nodes_.size())};
    group_->maximum(nodes);
    if (nodes[0] != -nodes[1])
        throw std::runtime_error("the processes' statistics caches diverged (" +
                                 std::to_string(uint64_t(-nodes[1])) + " to " +
                                 std::to_string(uint64_t(nodes[0])) +
                                 " nodes); their statistics cannot be pooled");
    const bool within = params_.withinVertexVariance;
    const size_t slots = nodes_.size() * kBinCount;
    const size_t perBin = kBinValues + (within ? kSplitValues : 0);
    std::vector<double> pooled(slots * perBin, 0.0);
    for (ThreadSplats& splats : threadBins_) {
        drain(splats);
        parallelFor(std::min(splats.bins.size(), slots), [&](size_t i) {
            BinTotals& b = splats.bins[i];
            double* out = &pooled[i * perBin];
            out[0] += b.count;
            for (int c = 0; c < 3; ++c) {
                out[1 + c] += b.sum[size_t(c)];
                out[4 + c] += b.sumSq[size_t(c)];
            }
            out[7] += b.cost;
            b = BinTotals{};
            if (within && i < splats.splitBins.size()) {
                SplitTotals& t = splats.splitBins[i];
                out[8] += t.degrees;
                for (int c = 0; c < 3; ++c) out[9 + c] += t.withinSq[size_t(c)];
                t = SplitTotals{};
            }
        });
    }
    group_->sum(pooled);
    parallelFor(slots, [&](size_t i) {
        const double* in = &pooled[i * perBin];
        if (in[0] == 0) return;
        BinTotals b;
        b.count = in[0];
        for (int c = 0; c < 3; ++c) {
            b.sum[size_t(c)] = in[1 + c];
            b.sumSq[size_t(c)] = in[4 + c];
        }
        b.cost = in[7];
        nodes_[i / kBinCount].training[i % kBinCount].add(b);
        if (within) {
            SplitTotals t;
            t.degrees = in[8];
            for (int c = 0; c < 3; ++c) t.withinSq[size_t(c)] = in[9 + c];
            splitTraining_[i].add(t);
        }
    });
}

namespace {
// FNV-1a over the bytes of values without padding.
struct Fnv1a {
    uint64_t h = 0xcbf29ce484222325ULL;
    template <class T>
    void add(const T& v) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(&v);
        for (size_t i = 0; i < sizeof(T); ++i) h = (h ^ bytes[i]) * 0x100000001b3ULL;
    }
    void add(const BinTotals& t) {
        add(t.count);
        for (int c = 0; c < 3; ++c) add(t.sum[size_t(c)]), add(t.sumSq[size_t(c)]);
        add(t.cost);
    }
};
}  // namespace

uint64_t StatisticsCache::contentHash() const {
    Fnv1a f;
    f.add(uint64_t(nodes_.size()));
    for (size_t i = 0; i < nodes_.size(); ++i) {
        f.add(tree_[i].firstChild);
        f.add(nodes_[i].depth);
        for (const BinTotals& t : nodes_[i].training) f.add(t);
        for (const BinTotals& t : nodes_[i].totals) f.add(t);
    }
    for (const SplitTotals& t : splitTraining_) {
        f.add(t.degrees);
        for (double v : t.withinSq) f.add(v);
    }
    for (const BinEstimate& e : resolved_) {
        f.add(uint8_t(e.valid));
        f.add(e.count);
        for (int c = 0; c < 3; ++c) f.add(e.mean[c]), f.add(e.factorR[c]), f.add(e.factorS[c]);
        f.add(e.meanCost);
        f.add(e.depth);
    }
    for (const BinDecision& d : decisions_) f.add(d);
    for (const EarlyUseState& e : earlyUse_) {
        f.add(e.own);
        f.add(e.fallback);
        f.add(e.score);
    }
    for (const PoolingState& p : pooling_) {
        for (float d : p.directional) f.add(d);
        f.add(p.pooled);
        f.add(p.score);
        f.add(uint8_t(p.pooling));
    }
    return f.h;
}

BinEstimate StatisticsCache::lookup(VertexKind kind, const Vec3& position, const Vec3& direction,
                                    int resolution) const {
    return resolved_[slotOf(kind, position, direction, resolution)];
}

void StatisticsCache::resolve(
    int node, std::array<const BinEstimate*, kBinCount> best,
    const std::vector<BinEstimate, HugePageAllocator<BinEstimate>>& derived, bool choosePooling,
    bool earlyUse, uint32_t pooledBins, const std::array<double, kBinCount>& familyScore) {
    const Node& n = nodes_[node];
    const double usable = double(params_.usableThreshold);
    // The root itself is never used; its children are the coarsest level used, whatever
    // their count; deeper nodes replace them once their bin is usable.
    if (n.depth >= 1) {
        for (int b = 0; b < kBinCount; ++b) {
            const size_t slot = size_t(node) * kBinCount + b;
            const BinEstimate& e = derived[slot];
            bool use = n.depth == 1 || (e.valid && e.count >= usable);
            // Decided by the count: no longer scored, and no part of its siblings' family
            // score (its last estimates, frozen below the count, would go on scoring).
            if (use && earlyUse) earlyUse_[slot] = EarlyUseState{};
            if (!use && earlyUse) {
                // Below the count: its own estimate against the coarser one, scored by the
                // next iteration's samples (rebuild()); used once the estimates of its
                // family (it and its siblings, which read the same coarser one) predicted
                // better than the coarser one. One bin's own score alone is fooled by a
                // heavy tail: light that reaches a region by rare paths (a caustic of a
                // small light) is missed by most of its bins for most of a render, and
                // each of them scores its dark estimate the better predictor of its next
                // samples, which miss it too; the family's pooled samples meet the tail
                // up to eight times as often (docs/performance.md, "A smaller light").
                EarlyUseState& state = earlyUse_[slot];
                const bool candidate =
                    e.valid && e.count >= double(params_.earlyUseMinSamples) && best[b];
                state.own = candidate ? secondMomentOf(e) : NAN;
                state.fallback = candidate ? secondMomentOf(*best[b]) : NAN;
                use = candidate && familyScore[size_t(b)] > 0;
            }
            if (use) {
                best[b] = &e;
                pooledBins &= ~(1u << b);
            }
        }
        if (choosePooling) {
            // What each choice would decide from in the next iteration, for its score; the
            // pooled estimate is a candidate once it is usable.
            PoolingState& state = pooling_[size_t(node)];
            const BinEstimate& pooled = pooledEstimates_[size_t(node)];
            const bool pooledUsable = pooled.valid && pooled.count >= usable;
            for (int b = 0; b < kBinCount; ++b)
                state.directional[size_t(b)] = best[b] ? secondMomentOf(*best[b]) : NAN;
            state.pooled = pooledUsable ? secondMomentOf(pooled) : NAN;
            // Without evidence (a score of zero) the bins decide, as at surfaces.
            state.pooling = pooledUsable && state.score < 0;
            if (state.pooling) {
                best.fill(&pooled);
                pooledBins = (1u << kBinCount) - 1;
            }
        }
    }
    const int first = tree_[node].firstChild;
    if (first < 0) {
        for (int b = 0; b < kBinCount; ++b)
            resolved_[size_t(node) * kBinCount + b] =
                best[b] != nullptr ? *best[b] : derived[size_t(node) * kBinCount + b];
        pooledLeafBins_ += size_t(std::popcount(pooledBins));
        return;
    }
    // The children's family score, of the children still below the count (one that reached
    // it is decided by the count, and its score is reset in its own resolve()).
    std::array<double, kBinCount> childrenScore{};
    if (earlyUse)
        for (int i = 0; i < 8; ++i)
            for (int b = 0; b < kBinCount; ++b) {
                const size_t slot = size_t(first + i) * kBinCount + size_t(b);
                if (!(derived[slot].valid && derived[slot].count >= usable))
                    childrenScore[size_t(b)] += earlyUse_[slot].score;
            }
    for (int i = 0; i < 8; ++i)
        resolve(first + i, best, derived, choosePooling, earlyUse, pooledBins, childrenScore);
}

void StatisticsCache::accumulate(int node) {
    Node& n = nodes_[node];
    n.totals = n.training;
    const bool within = !splitTotals_.empty();
    const size_t base = size_t(node) * kBinCount;
    if (within)
        for (int b = 0; b < kBinCount; ++b) splitTotals_[base + b] = splitTraining_[base + b];
    const int first = tree_[node].firstChild;
    if (first < 0) return;
    for (int i = 0; i < 8; ++i) {
        accumulate(first + i);
        const size_t childBase = size_t(first + i) * kBinCount;
        for (int b = 0; b < kBinCount; ++b) {
            n.totals[b].add(nodes_[first + i].totals[b]);
            if (within) splitTotals_[base + b].add(splitTotals_[childBase + b]);
        }
    }
}

void StatisticsCache::collectLeaves(int node, std::vector<int>& leaves) const {
    if (tree_[node].firstChild < 0) {
        leaves.push_back(node);
        return;
    }
    for (int i = 0; i < 8; ++i) collectLeaves(tree_[node].firstChild + i, leaves);
}

size_t StatisticsCache::bytesFor(size_t nodes) const {
    return nodes * nodeBytes(params_.withinVertexVariance, params_.earsDecisions, threads_,
                             params_.adaptiveMediumPooling, params_.earlyUseMinSamples > 0) +
           gridBytes() + splatLogBytes(threads_);
}

void StatisticsCache::split(int node) {
    const Bounds3 b = nodes_[node].bounds;
    const Vec3 c = b.center();
    const int depth = nodes_[node].depth + 1;
    tree_[node].firstChild = static_cast<int32_t>(nodes_.size());
    for (int i = 0; i < 8; ++i) {
        Node& child = nodes_.emplace_back();
        child.depth = depth;
        child.bounds.lo = Vec3(i & 1 ? c.x : b.lo.x, i & 2 ? c.y : b.lo.y, i & 4 ? c.z : b.lo.z);
        child.bounds.hi = Vec3(i & 1 ? b.hi.x : c.x, i & 2 ? b.hi.y : c.y, i & 4 ? b.hi.z : c.z);
        tree_.push_back({child.bounds.center(), -1});
        if (params_.adaptiveMediumPooling)
            pooling_.push_back(PoolingState::fresh(pooling_[size_t(node)].pooling));
    }
}

void StatisticsCache::rebuild() {
    if (params_.withinVertexVariance) {
        // Nodes added by the last rebuild's splits get their (empty) within-vertex sums.
        growExactly(splitTraining_, nodes_.size() * kBinCount);
        growExactly(splitTotals_, nodes_.size() * kBinCount);
    }
    // The medium nodes' totals before this iteration, for the pooling scores.
    const bool pooling = params_.adaptiveMediumPooling && params_.mediumVertices;
    std::vector<int> mediumNodes;
    std::vector<std::array<BinSecondMoment, kBinCount>> before;
    if (pooling) {
        collectSubtree(root(VertexKind::Medium), mediumNodes);
        before.resize(mediumNodes.size());
        // flushThreadBins() scales the earlier samples by the history weight.
        for (size_t i = 0; i < mediumNodes.size(); ++i)
            before[i] = secondMoments(mediumNodes[i], params_.historyWeight);
    }
    const bool earlyUse = params_.earlyUseMinSamples > 0;
    std::vector<std::array<BinSecondMoment, kBinCount>> beforeAll;
    if (earlyUse) {
        beforeAll.resize(earlyUse_.size() / kBinCount);
        for (size_t i = 0; i < beforeAll.size(); ++i)
            beforeAll[i] = secondMoments(int(i), params_.historyWeight);
    }
    flushThreadBins();
    for (int k = 0; k < kKindCount; ++k) accumulate(k);
    if (pooling) scorePooling(mediumNodes, before);
    if (earlyUse) scoreEarlyUse(beforeAll);

    // Leaves whose busiest bin passed the split threshold; the busiest split first, so that
    // the memory cap, when it bites, keeps the resolution where the samples are.
    // A pooling medium leaf decides from all its samples: they count as one bin.
    std::vector<std::pair<double, int>> candidates;
    for (int k = 0; k < kKindCount; ++k) {
        std::vector<int> leaves;
        collectLeaves(k, leaves);
        for (int leaf : leaves) {
            if (nodes_[leaf].depth >= params_.maxDepth) continue;
            double busiest = 0, all = 0;
            for (const BinTotals& t : nodes_[leaf].totals) {
                busiest = std::max(busiest, t.count);
                all += t.count;
            }
            if (pooling && k == root(VertexKind::Medium) && pooling_[size_t(leaf)].pooling)
                busiest = all;
            if (busiest >= double(params_.splitThreshold)) candidates.emplace_back(busiest, leaf);
        }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    // As many as the cap holds. Their traversal nodes are allocated at once: a vector's
    // geometric growth would take up to twice what the cap counts (nodes_, a deque, grows
    // by blocks).
    size_t splits = 0;
    while (splits < candidates.size() &&
           bytesFor(nodes_.size() + 8 * (splits + 1)) <= params_.memoryCapBytes)
        ++splits;
    tree_.reserve(tree_.size() + 8 * splits);
    if (params_.adaptiveMediumPooling) pooling_.reserve(pooling_.size() + 8 * splits);
    for (size_t i = 0; i < splits; ++i) split(candidates[i].second);

    // New children start empty (count 0, invalid), so lookups fall back to their parent.
    growExactly(derived_, nodes_.size() * kBinCount);
    if (earlyUse) growExactly(earlyUse_, nodes_.size() * kBinCount);
    if (pooling) {
        // Only medium nodes read a pooled estimate (those split off just now included).
        growExactly(pooledEstimates_, nodes_.size());
        mediumNodes.clear();
        collectSubtree(root(VertexKind::Medium), mediumNodes);
        parallelFor(mediumNodes.size(), [&](size_t m) {
            const size_t i = size_t(mediumNodes[m]);
            // Children split off in this rebuild have no within-vertex sums yet.
            const bool within = (i + 1) * kBinCount <= splitTotals_.size();
            BinTotals all;
            SplitTotals allWithin;
            for (int b = 0; b < kBinCount; ++b) {
                all.add(nodes_[i].totals[b]);
                if (within) allWithin.add(splitTotals_[i * kBinCount + size_t(b)]);
            }
            pooledEstimates_[i] =
                deriveEstimate(all, within ? &allWithin : nullptr, nodes_[i].depth, params_);
        });
    }
    parallelFor(nodes_.size(), [&](size_t i) {
        for (int b = 0; b < kBinCount; ++b) {
            // Children split off in this rebuild have no within-vertex sums yet.
            const size_t slot = i * kBinCount + size_t(b);
            const SplitTotals* within = slot < splitTotals_.size() ? &splitTotals_[slot] : nullptr;
            derived_[slot] = deriveEstimate(nodes_[i].totals[b], within, nodes_[i].depth, params_);
        }
    });
    // resolve() writes every leaf's entries; interior entries are never read.
    growExactly(resolved_, nodes_.size() * kBinCount);
    pooledLeafBins_ = 0;
    for (int k = 0; k < kKindCount; ++k)
        resolve(k, {}, derived_, pooling && k == root(VertexKind::Medium),
                earlyUse && k == root(VertexKind::Surface), 0, {});
    if (pooling)
        pooledMediumBinFraction_ =
            double(pooledLeafBins_) / double(leafCount(VertexKind::Medium) * kBinCount);
    if (params_.earsDecisions) {
        growExactly(decisions_, resolved_.size());
        parallelFor(resolved_.size(), [&](size_t i) {
            decisions_[i] = BinDecision::from(resolved_[i], params_.minDecisionSamples);
        });
    }
    buildGrid();
}

BinTotals StatisticsCache::totals(VertexKind kind, const Vec3& position, const Vec3& direction,
                                  int depth, int resolution) const {
    int node = root(kind);
    while (tree_[node].firstChild >= 0 && nodes_[node].depth < depth)
        node = tree_[node].firstChild + childIndex(node, position);
    return nodes_[node].totals[size_t(directionBin(direction, resolution))];
}

double StatisticsCache::earlyUseScore(const Vec3& position, const Vec3& direction) const {
    const size_t slot = size_t(findLeaf(VertexKind::Surface, position)) * kBinCount +
                        size_t(directionBin(direction, kDirectionResolution));
    return slot < earlyUse_.size() ? earlyUse_[slot].score : 0.0;
}

int StatisticsCache::leafDepth(VertexKind kind, const Vec3& position) const {
    return nodes_[findLeaf(kind, position)].depth;
}

Bounds3 StatisticsCache::leafBounds(VertexKind kind, const Vec3& position) const {
    return nodes_[findLeaf(kind, position)].bounds;
}

void StatisticsCache::collectSubtree(int node, std::vector<int>& nodes) const {
    nodes.push_back(node);
    if (tree_[node].firstChild < 0) return;
    for (int i = 0; i < 8; ++i) collectSubtree(tree_[node].firstChild + i, nodes);
}

std::array<BinSecondMoment, StatisticsCache::kBinCount> StatisticsCache::secondMoments(
    int node, double weight) const {
    std::array<BinSecondMoment, kBinCount> moments;
    for (int b = 0; b < kBinCount; ++b) {
        const BinTotals& t = nodes_[size_t(node)].totals[size_t(b)];
        moments[size_t(b)] = {t.count * weight,
                              (t.sumSq[0] + t.sumSq[1] + t.sumSq[2]) / 3.0 * weight};
    }
    return moments;
}

void StatisticsCache::scorePooling(
    const std::vector<int>& nodes,
    const std::vector<std::array<BinSecondMoment, kBinCount>>& before) {
    parallelFor(nodes.size(), [&](size_t i) {
        PoolingState& state = pooling_[size_t(nodes[i])];
        std::array<BinSecondMoment, kBinCount> iteration = secondMoments(nodes[i]);
        for (int b = 0; b < kBinCount; ++b) {
            iteration[size_t(b)].count -= before[i][size_t(b)].count;
            iteration[size_t(b)].sumSq -= before[i][size_t(b)].sumSq;
        }
        state.score = state.score * params_.historyWeight +
                      poolingScoreChange(state.directional, state.pooled, iteration);
    });
}

void StatisticsCache::scoreEarlyUse(
    const std::vector<std::array<BinSecondMoment, kBinCount>>& before) {
    parallelFor(before.size(), [&](size_t i) {
        std::array<BinSecondMoment, kBinCount> iteration = secondMoments(int(i));
        for (size_t b = 0; b < kBinCount; ++b) {
            EarlyUseState& state = earlyUse_[i * kBinCount + b];
            iteration[b].count -= before[i][b].count;
            iteration[b].sumSq -= before[i][b].sumSq;
            state.score = state.score * params_.historyWeight +
                          poolingScoreChange(std::span<const float>(&state.own, 1), state.fallback,
                                             std::span(&iteration[b], 1));
        }
    });
}

size_t StatisticsCache::leafCount(VertexKind kind) const {
    std::vector<int> leaves;
    collectLeaves(root(kind), leaves);
    return leaves.size();
}

size_t StatisticsCache::nodeBytes(bool withinVertexVariance, bool earsDecisions, int threads,
                                  bool adaptiveMediumPooling, bool earlyUse) {
    const size_t within = withinVertexVariance ? 2 * kBinCount * sizeof(SplitTotals) : 0;
    const size_t pooling = adaptiveMediumPooling ? sizeof(PoolingState) + sizeof(BinEstimate) : 0;
    const size_t decisions = earsDecisions ? kBinCount * sizeof(BinDecision) : 0;
    const size_t early = earlyUse ? kBinCount * sizeof(EarlyUseState) : 0;
    // resolved_ and derived_ hold one estimate per bin each.
    const size_t estimates = 2 * kBinCount * sizeof(BinEstimate);
    return sizeof(Node) + sizeof(TraversalNode) + estimates + within + decisions + pooling + early +
           size_t(std::max(threads, 0)) * threadBinBytes(withinVertexVariance);
}

size_t StatisticsCache::splatLogBytes(int threads) {
    // Each render thread's log is allocated once, at its full batch.
    return size_t(std::max(threads, 0)) * kSplatBatch * sizeof(PendingSplat);
}

size_t StatisticsCache::threadBinBytes(bool withinVertexVariance) {
    return kBinCount * (sizeof(BinTotals) + (withinVertexVariance ? sizeof(SplitTotals) : 0));
}

size_t StatisticsCache::memoryBytes() const {
    size_t bytes =
        nodes_.size() * nodeBytes(params_.withinVertexVariance, params_.earsDecisions, 0,
                                  params_.adaptiveMediumPooling, params_.earlyUseMinSamples > 0);
    // The splat bins as allocated (each thread grows its own on demand).
    for (const ThreadSplats& t : threadBins_)
        bytes += t.bins.capacity() * sizeof(BinTotals) +
                 t.splitBins.capacity() * sizeof(SplitTotals) +
                 t.pending.capacity() * sizeof(PendingSplat);
    return bytes + grid_.size() * sizeof(int32_t);
}

}  // namespace ears
