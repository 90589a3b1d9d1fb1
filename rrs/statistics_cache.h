// The EARS "5D" statistics cache (Rath et al. 2022, Sec. 5.3): an octree over the scene
// bounds whose every node holds a 4 x 4 histogram over the arriving direction. Each bin
// accumulates, over all iterations (optionally decayed, CacheParams::historyWeight), the
// count, the RGB first and second moments of the reflected-radiance estimate Lr of a
// single continuation, and the continuations' cost.
//
// Concurrency: splat() is called from every render thread during a pass. The tree shape is
// frozen during a pass (only rebuild() changes it), so a splat is a lock-free descent plus
// an append to the calling thread's log, added in batches into the thread's own copy of
// the bins; rebuild() folds the per-thread copies into the tree, so hot bins never bounce
// between cores. rebuild(), between iterations, sums the subtrees, derives the per-bin
// decision factors and splits leaves; lookups read only those derived values, so
// decisions of iteration i use the statistics up to i - 1, as the fixed-point scheme
// requires.
//
// Medium vertices: kept in a second octree with its own root (VertexKind), so surface and
// medium statistics never mix, sharing one memory budget. The medium root covers the
// media's bounds (CacheParams::mediumBounds), not the scene's, so that a small cloud in a
// large scene gets cells of its own. Their directional bins are the same world-frame
// equal-area bins of the arriving direction, at a resolution that suits the medium's
// phase function (rrs/direction_bins.h): an isotropic medium's in-scattered radiance does
// not depend on the arriving direction, so one bin pools all its samples (16x the samples
// per bin); a forward- or back-scattering one needs more bins as its lobe narrows. With
// CacheParams::adaptiveMediumPooling each medium node also chooses, by how well each
// predicted its samples, between its bins and all its directions pooled.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include <tbb/cache_aligned_allocator.h>
#include <tbb/enumerable_thread_specific.h>

#include "core/bfloat16.h"
#include "core/huge_page_allocator.h"
#include "core/process_group.h"
#include "core/rgb.h"
#include "core/vec.h"
#include "rrs/direction_pooling.h"
#include "rrs/vertex_context.h"

namespace ears {

struct CacheParams {
    Bounds3 bounds;                    // scene bounds; invalid -> unit cube
    Bounds3 mediumBounds;              // the medium root's; invalid -> `bounds`
    uint64_t usableThreshold = 40000;  // samples before a bin is used for decisions
    // A surface bin of fewer than usableThreshold samples is used all the same once it
    // holds this many and the estimates of its family (it and its seven siblings) have
    // predicted their next samples better than the coarser estimate their vertices read
    // instead (the score of rrs/direction_pooling.h, summed over the family: one bin's own
    // score is fooled by a tail it has not met, resolve() says how). 0: the count alone
    // decides, as the authors'. Their count suits their sample
    // rate; on a small or short render the bins pass it late and decide from coarse nodes.
    // Medium bins keep the count: their second moments are heavy-tailed where light
    // scatters many times, and a thin estimate that misses the tail scores as the better
    // predictor of samples that miss it too (docs/performance.md, "Early use of surface
    // bins"); adaptive pooling gives them their samples sooner instead.
    uint64_t earlyUseMinSamples = 0;
    uint64_t splitThreshold = 20000;           // a leaf splits when one of its bins has this many
    size_t memoryCapBytes = size_t(24) << 20;  // no split beyond it
    // Initial uniform 8^3 grid of leaves; fewer levels when the memory cap cannot hold them
    // (params() reports the depth used).
    int presplitDepth = 3;
    // False when the scene has no media: the medium root stays one leaf, so the 584 nodes
    // its pre-split would add (a fifth of what the cap holds with two threads) go to surfaces.
    bool mediumVertices = true;
    int maxDepth = 24;
    // Weight of the statistics of earlier iterations at each rebuild(): 1 keeps them all
    // (the authors' choice), w < 1 decays them geometrically so the estimates follow the
    // current RRS factors (the fixed point asks for the previous iteration's statistics).
    double historyWeight = 1.0;
    // The splitting factor needs the variance of a continuation at a fixed vertex. The bin
    // variance the authors use adds the spread of the vertices' means across the bin
    // (positions and directions), which splitting cannot reduce, so coarse bins over-split.
    // When set, factorS uses the pooled variance among the continuations of split vertices
    // once a bin has `minSplitDegrees` of them (the bin variance before that).
    bool withinVertexVariance = false;
    double minSplitDegrees = 1000;
    // Keep the compact EARS decision table (BinDecision) next to the estimates; the EARS
    // policies ask for it, the others pay neither its memory nor its rebuild.
    bool earsDecisions = false;
    // A decision (BinDecision) is valid only for a bin of at least this many samples.
    uint64_t minDecisionSamples = 0;
    // Medium nodes choose, from how well each predicted their next samples, between their
    // direction bins (with the coarser nodes' bins where theirs are thin) and the estimate
    // of all directions pooled (rrs/direction_pooling.h). False: every bin decides from
    // its own samples or a coarser node's, as at surfaces.
    bool adaptiveMediumPooling = false;
};

// Sums of one bin (double accumulators), one cache line each so that an add touches one.
struct alignas(64) BinTotals {
    double count = 0;
    std::array<double, 3> sum{};
    std::array<double, 3> sumSq{};
    double cost = 0;

    void add(const BinTotals& o) {
        count += o.count;
        for (int c = 0; c < 3; ++c) {
            sum[c] += o.sum[c];
            sumSq[c] += o.sumSq[c];
        }
        cost += o.cost;
    }
    void scale(double w) {
        count *= w;
        for (int c = 0; c < 3; ++c) {
            sum[c] *= w;
            sumSq[c] *= w;
        }
        cost *= w;
    }
};

// Over the split vertices (n >= 2) of a bin: the sum of (n - 1) and, per channel, the sum
// of sumSq - sum^2 / n, so that withinSq / degrees is the pooled variance of one
// continuation at a fixed vertex (see CacheParams::withinVertexVariance).
struct SplitTotals {
    double degrees = 0;
    std::array<double, 3> withinSq{};

    void add(const SplitTotals& o) {
        degrees += o.degrees;
        for (int c = 0; c < 3; ++c) withinSq[c] += o.withinSq[c];
    }
    void scale(double w) {
        degrees *= w;
        for (int c = 0; c < 3; ++c) withinSq[c] *= w;
    }
};

// What a decision needs from a bin, derived at rebuild() time (the authors' per-bin
// factors): E = M1/n, factorR = (M2/n)/(cost/n), factorS = max(M2/n - E^2, 0)/(cost/n);
// with withinVertexVariance, factorS takes the smaller pooled within-vertex variance once
// the bin has minSplitDegrees of it.
// One cache line each, so that the one lookup per vertex costs at most one miss.
struct alignas(64) BinEstimate {
    bool valid = false;  // the bin has samples
    double count = 0;
    Rgb mean;     // E[Lr]
    Rgb factorR;  // E[Lr^2] / E[cost]
    Rgb factorS;  // Var[Lr] / E[cost]
    float meanCost = 0;
    int depth = -1;  // octree depth of the node the estimate comes from
};
static_assert(sizeof(BinEstimate) == 64, "a bin estimate fills exactly one cache line");

// What an EARS decision reads from a bin, in 16 bytes: factorR and factorS as bfloat16
// (float's range, 8 significant bits). The table of every bin is then a quarter of the
// estimates', and far more of it stays in L2 while the ray tracer runs. q is the square
// root of a weighted sum of these factors, so their relative rounding error of at most
// 2^-8 moves q by at most 2^-9 (0.2 %); that only changes efficiency, never the
// estimator's mean (any q is unbiased).
struct alignas(16) BinDecision {
    std::array<uint16_t, 3> factorR{}, factorS{};
    uint16_t valid = 0;  // the bin has at least the minimum samples for a decision
    uint16_t unused = 0;

    static BinDecision from(const BinEstimate& e, uint64_t minSamples = 0) {
        BinDecision d;
        d.valid = e.valid && e.count >= double(minSamples) ? 1 : 0;
        for (int c = 0; c < 3; ++c) {
            d.factorR[c] = toBfloat16(e.factorR[c]);
            d.factorS[c] = toBfloat16(e.factorS[c]);
        }
        return d;
    }
    Rgb rouletteFactor() const {
        return Rgb(fromBfloat16(factorR[0]), fromBfloat16(factorR[1]), fromBfloat16(factorR[2]));
    }
    Rgb splittingFactor() const {
        return Rgb(fromBfloat16(factorS[0]), fromBfloat16(factorS[1]), fromBfloat16(factorS[2]));
    }
};
static_assert(sizeof(BinDecision) == 16, "four bin decisions share a cache line");

class StatisticsCache {
public:
    static constexpr int kDirectionResolution = 4;
    static constexpr int kBinCount = kDirectionResolution * kDirectionResolution;
    static constexpr int kKindCount = 2;

    explicit StatisticsCache(const CacheParams& params);

    // Cylindrical equal-area world-frame bin of a direction at `resolution` r (1, 2 or 4
    // bins per axis): u = (z + 1) / 2, v = atan2(y, x) / (2 pi) wrapped to [0, 1);
    // bin = r * int(r u) + int(r v). Resolution 1 is a single bin.
    static int directionBin(const Vec3& direction, int resolution = kDirectionResolution);

    // Thread-safe. `sum`/`sumSq` are sums over `n` continuations, `cost` their total cost.
    void splat(VertexKind kind, const Vec3& position, const Vec3& direction, const Rgb& sum,
               const Rgb& sumSq, double cost, int n, int resolution = kDirectionResolution);

    // The estimate of the deepest node on the position's path whose bin has at least
    // usableThreshold samples; the root's children are always accepted as a fallback.
    // Thread-safe against other lookups and splats (not against rebuild()).
    BinEstimate lookup(VertexKind kind, const Vec3& position, const Vec3& direction,
                       int resolution = kDirectionResolution) const;
    // The same in two steps, for callers that also splat at the vertex: the slot (leaf and
    // bin) is valid until the next rebuild().
    size_t slotOf(VertexKind kind, const Vec3& position, const Vec3& direction,
                  int resolution = kDirectionResolution) const {
        return size_t(findLeaf(kind, position)) * kBinCount +
               size_t(directionBin(direction, resolution));
    }
    const BinEstimate& estimateAt(size_t slot) const { return resolved_[slot]; }
    // The same bin's EARS decision data (only with CacheParams::earsDecisions).
    const BinDecision& decisionAt(size_t slot) const { return decisions_[slot]; }
    // Starts loading what a decision at the slot will read (the decision table if there is
    // one): that read misses the cache almost always, and the caller has the vertex's
    // shading to do in the meantime.
    void prefetchForDecision(size_t slot) const {
        if (!decisions_.empty())
            __builtin_prefetch(&decisions_[slot]);
        else
            __builtin_prefetch(&resolved_[slot]);
    }
    // Inline: once per vertex. The splat goes into this thread's log, drained in batches.
    void splatAt(size_t slot, const Rgb& sum, const Rgb& sumSq, double cost, int n) {
        if (n <= 0) return;
        // A non-finite sample would poison the bin for the rest of the render.
        if (!sum.isFinite() || !sumSq.isFinite() || !std::isfinite(cost)) return;
        ThreadSplats& mine = threadBins_.local();
        if (mine.pending.capacity() == 0) mine.pending.reserve(kSplatBatch);
        mine.pending.push_back({slot, sum, sumSq, n, cost});
        if (mine.pending.size() >= kSplatBatch) drain(mine);
    }

    // Single-threaded, between passes: subtree sums, derived estimates, leaf splits.
    void rebuild();

    // Renders on several processes (MPI): from now on rebuild() sums the splats of the
    // iteration over `group` before adding them, so every process folds in the same totals,
    // splits the same leaves (decided from the pooled counts) and derives the same decision
    // tables. All processes must rebuild together. Null (or one process): local only.
    // Collective: the processes also agree on the render threads the memory cap reserves
    // splat bins for (the most any of them has), since the cap decides which leaves split,
    // and build the initial tree again for that count (throwing InputError, on every
    // process alike, when the cap cannot hold its minimum). So it must come before the
    // first splat: statistics gathered before it are dropped. A second call with the same
    // group does nothing.
    void shareWith(const ProcessGroup* group);
    // A hash of everything a decision or a later rebuild reads: the tree, every node's
    // training sums and subtree totals, the resolved estimates and the decision table.
    // Processes that share statistics hold equal hashes after every rebuild.
    uint64_t contentHash() const;
    // Bytes of one rebuild's exchange with the other processes (the pooled splats).
    size_t exchangeBytes() const;

    // Inspection (tests, statistics output). `depth` selects the node on the path at that
    // depth (or the leaf if the path is shallower); totals are as of the last rebuild().
    BinTotals totals(VertexKind kind, const Vec3& position, const Vec3& direction, int depth,
                     int resolution = kDirectionResolution) const;
    // The early-use score of the surface leaf bin at (position, direction): > 0 when its own
    // estimate has predicted its samples better than the coarser one (0 without early use).
    double earlyUseScore(const Vec3& position, const Vec3& direction) const;
    // The bounds of a kind's root.
    const Bounds3& rootBounds(VertexKind kind) const { return kindBounds_[size_t(root(kind))]; }
    int leafDepth(VertexKind kind, const Vec3& position) const;
    Bounds3 leafBounds(VertexKind kind, const Vec3& position) const;
    size_t nodeCount() const { return nodes_.size(); }
    size_t leafCount(VertexKind kind) const;
    // The fraction of the medium leaves' direction bins whose decisions read a pooled
    // estimate, their leaf's or a coarser node's (CacheParams::adaptiveMediumPooling), as of
    // the last rebuild.
    double pooledMediumBinFraction() const { return pooledMediumBinFraction_; }
    // Everything the cache allocates: the nodes, the derived tables, the descent grid and
    // every render thread's splat bins.
    size_t memoryBytes() const;
    // What the memory cap reserves for a tree of `nodes` nodes (the splat bins and logs of
    // threads() render threads and the largest descent grid included).
    size_t bytesFor(size_t nodes) const;
    // Bytes per node counted against the memory cap (the within-vertex sums add to it),
    // including one set of splat bins per render thread.
    static size_t nodeBytes(bool withinVertexVariance = false, bool earsDecisions = false,
                            int threads = 1, bool adaptiveMediumPooling = false,
                            bool earlyUse = false);
    // One render thread's splat bins of one node.
    static size_t threadBinBytes(bool withinVertexVariance);
    // The logs of pending splats of `threads` render threads (one batch each).
    static size_t splatLogBytes(int threads);
    // Render threads whose splat bins the memory cap reserves (oneTBB's limit at creation).
    int threads() const { return threads_; }
    // The descent grid's largest size, reserved within the memory cap.
    static size_t gridBytes() {
        return kKindCount * (size_t(1) << (3 * kMaxGridDepth)) * sizeof(int32_t);
    }
    const CacheParams& params() const { return params_; }
    // The pre-split depth the parameters asked for; params().presplitDepth is what fitted.
    int requestedPresplitDepth() const { return requestedPresplitDepth_; }

private:
    // A splat waiting to be added to its bin. Splats are logged and added in batches: the
    // bin add misses the cache almost always (the vertex's subtree ran in between), and a
    // tight loop of independent adds overlaps those misses where the render code cannot.
    struct PendingSplat {
        size_t slot;
        Rgb sum, sumSq;
        int n;
        double cost;
    };
    // One thread's unsynchronized sums, indexed node * kBinCount + bin and grown on demand,
    // folded into the nodes' training sums at rebuild().
    struct ThreadSplats {
        std::vector<BinTotals, HugePageAllocator<BinTotals>> bins;
        std::vector<SplitTotals, HugePageAllocator<SplitTotals>>
            splitBins;  // with withinVertexVariance
        std::vector<PendingSplat> pending;
    };
    static constexpr size_t kSplatBatch = 2048;
    void drain(ThreadSplats& splats) const;
    void flushThreadBins();
    // flushThreadBins() across processes: this process's splats of the iteration, summed
    // over group_, into the training sums.
    void poolThreadBins();

    struct Node {
        Bounds3 bounds;
        int depth = 0;
        // Samples that arrived while this node was a leaf (decayed by historyWeight).
        std::array<BinTotals, kBinCount> training;
        // Training of the whole subtree, as of the last rebuild.
        std::array<BinTotals, kBinCount> totals;
    };
    // The per-ray descent touches only this compact array (16 bytes a node, so the upper
    // levels stay in L1/L2), then one bin.
    struct TraversalNode {
        Vec3 center;
        int32_t firstChild = -1;  // first of 8 contiguous children, or -1 for a leaf
    };

    int root(VertexKind kind) const { return kind == VertexKind::Surface ? 0 : 1; }
    int childIndex(int node, const Vec3& p) const {
        const Vec3& c = tree_[node].center;
        return (p.x >= c.x ? 1 : 0) | (p.y >= c.y ? 2 : 0) | (p.z >= c.z ? 4 : 0);
    }
    int findLeaf(VertexKind kind, const Vec3& p) const;
    // The first levels of the descent, replaced by one read: a uniform grid at depth
    // gridDepth_ (the deepest leaf, at most kMaxGridDepth) holding, per cell and kind, the
    // node of depth <= gridDepth_ that contains the cell. The descent runs right after the
    // ray tracer has evicted the tree from L1, so each level it skips saves a cache hit
    // on the critical path of every vertex.
    static constexpr int kMaxGridDepth = 5;  // 32^3 cells, 128 KiB per kind
    void buildGrid();
    int gridCell(int kindRoot, const Vec3& p) const;
    void split(int node);
    void accumulate(int node);
    // `pooledBins`: a bit per bin whose `best` is a pooled estimate (for the fraction the
    // JSON reports).
    // `familyScore`: per bin, the early-use score summed over the node and its seven
    // siblings (what decides early use, see resolve()); unused at the roots.
    void resolve(int node, std::array<const BinEstimate*, kBinCount> best,
                 const std::vector<BinEstimate, HugePageAllocator<BinEstimate>>& derived,
                 bool choosePooling, bool earlyUse, uint32_t pooledBins,
                 const std::array<double, kBinCount>& familyScore);
    void collectLeaves(int node, std::vector<int>& leaves) const;
    void collectSubtree(int node, std::vector<int>& nodes) const;
    // adaptiveMediumPooling: adds the iteration's samples of the medium nodes `nodes`
    // (their totals now, minus `before`, the totals they had, as decayed) to their scores.
    void scorePooling(const std::vector<int>& nodes,
                      const std::vector<std::array<BinSecondMoment, kBinCount>>& before);
    // earlyUseMinSamples: the same for every node's bins below the usable count (their
    // totals before this iteration's samples are `before`, indexed by node).
    void scoreEarlyUse(const std::vector<std::array<BinSecondMoment, kBinCount>>& before);
    // A node's totals as second moments (the mean of Lr^2 over the colour channels).
    std::array<BinSecondMoment, kBinCount> secondMoments(int node, double weight = 1.0) const;
    // The roots and the uniform pre-split that fits under the memory cap.
    void buildInitialTree();

    CacheParams params_;
    // Node storage never relocates (deque), so concurrent splats may hold references.
    std::deque<Node> nodes_;
    std::vector<TraversalNode> tree_;
    int gridDepth_ = 0, gridResolution_ = 1;
    size_t gridCells_ = 1;  // gridResolution_^3, per kind
    std::array<Bounds3, kKindCount> kindBounds_;
    std::array<Vec3, kKindCount> gridScale_;  // cells per unit length along each axis
    int threads_ = 1;                      // render threads whose splat bins the memory cap counts
    int requestedPresplitDepth_ = 3;       // params_.presplitDepth is the depth that fitted
    const ProcessGroup* group_ = nullptr;  // shareWith(); null: this process alone
    // kind * gridResolution_^3 + cell -> the leaf containing the cell, or ~node for the
    // interior node at the grid's depth whose subtree the lookup descends.
    std::vector<int32_t> grid_;
    // For every leaf and bin, the estimate of its deepest usable ancestor, resolved at
    // rebuild() time so that a lookup is one descent and one read (entries of interior
    // nodes are unused).
    std::vector<BinEstimate, HugePageAllocator<BinEstimate>> resolved_;
    // Every node's own estimate: rebuild()'s scratch, kept so that its pages stay mapped.
    std::vector<BinEstimate, HugePageAllocator<BinEstimate>> derived_;
    // BinDecision::from(resolved_[slot]) per slot, with CacheParams::earsDecisions.
    std::vector<BinDecision, HugePageAllocator<BinDecision>> decisions_;
    // The within-vertex sums of every node and bin (training, and subtree totals), indexed
    // node * kBinCount + bin; empty unless params_.withinVertexVariance, so that the default
    // cache pays neither their memory nor their adds.
    std::vector<SplitTotals> splitTraining_, splitTotals_;
    // With adaptiveMediumPooling, per node (only medium nodes use them): the choice between
    // its direction bins and its pooled estimate (rrs/direction_pooling.h), and that
    // pooled estimate. A new child starts with its parent's choice and a score of zero.
    struct PoolingState {
        std::array<float, kBinCount> directional;  // what each bin decided from: E[Lr^2]
        float pooled;                              // the pooled E[Lr^2]; NaN: not usable
        double score = 0;                          // > 0: the bins predicted better
        bool pooling = false;                      // decisions read the pooled estimate

        // A node's state before its first rebuild: no predictions yet.
        static PoolingState fresh(bool pooling) {
            PoolingState state;
            state.directional.fill(NAN);
            state.pooled = NAN;
            state.pooling = pooling;
            return state;
        }
    };
    std::vector<PoolingState> pooling_;
    // With earlyUseMinSamples, per node and bin below the usable count: the E[Lr^2] of its
    // own estimate and of the coarser one its vertices read, as of the last rebuild, and
    // the score of the two against the bin's later samples (> 0: its own predicted better).
    struct EarlyUseState {
        float own = NAN;
        float fallback = NAN;
        double score = 0;
    };
    std::vector<EarlyUseState> earlyUse_;
    std::vector<BinEstimate, HugePageAllocator<BinEstimate>> pooledEstimates_;
    double pooledMediumBinFraction_ = 0;
    size_t pooledLeafBins_ = 0;  // resolve()'s count for pooledMediumBinFraction_
    // Per-thread splat buffers; native thread-local storage keys (ets_key_per_instance)
    // make local() a TLS read rather than a hash lookup, since it runs once per vertex.
    tbb::enumerable_thread_specific<ThreadSplats, tbb::cache_aligned_allocator<ThreadSplats>,
                                    tbb::ets_key_per_instance>
        threadBins_;
};

// Inline: both run once per vertex on the render threads.
inline int StatisticsCache::directionBin(const Vec3& d, int res) {
    if (res <= 1) return 0;
    const float u = (clampValue(d.z, -1.0f, 1.0f) + 1.0f) * 0.5f;
    const int iu = clampValue(static_cast<int>(u * float(res)), 0, res - 1);
    // v = atan2(y, x) / (2 pi) wrapped to [0, 1), cut in `res`: with four azimuthal bins
    // the bin is the quadrant of (x, y), with two the half-plane, found without the atan2
    // (which dominated the lookup). Boundaries follow atan2: angle 0 (y = 0, x > 0) starts
    // bin 0, pi/2 bin 1, pi bin 2, 3 pi / 2 bin 3; the undefined direction x = y = 0 has
    // atan2 = 0, bin 0.
    static_assert(kDirectionResolution == 4, "quadrant binning assumes 4 azimuthal bins");
    int iv = 0;
    if (d.y > 0 && d.x <= 0)
        iv = 1;
    else if (d.x < 0 && d.y <= 0)
        iv = 2;
    else if (d.y < 0 && d.x >= 0)
        iv = 3;
    if (res == 2) iv >>= 1;  // quadrants 0, 1 are angles [0, pi), 2, 3 are [pi, 2 pi)
    return iu * res + iv;
}

inline int StatisticsCache::gridCell(int kindRoot, const Vec3& p) const {
    const float top = float(gridResolution_ - 1);
    // Written so that NaN lands in cell 0 and far-away points in the border cells.
    const auto axis = [top](float offset, float scale) {
        const float f = offset * scale;
        return int(f >= 0.0f ? (f < top ? f : top) : 0.0f);
    };
    const Vec3& lo = kindBounds_[size_t(kindRoot)].lo;
    const Vec3& scale = gridScale_[size_t(kindRoot)];
    const int ix = axis(p.x - lo.x, scale.x), iy = axis(p.y - lo.y, scale.y),
              iz = axis(p.z - lo.z, scale.z);
    return (iz * gridResolution_ + iy) * gridResolution_ + ix;
}

inline int StatisticsCache::findLeaf(VertexKind kind, const Vec3& p) const {
    const int r = root(kind);
    const int entry = grid_[size_t(r) * gridCells_ + size_t(gridCell(r, p))];
    if (entry >= 0) return entry;  // the cell lies inside this leaf
    int node = ~entry;             // an interior node at the grid's depth
    do {
        node = tree_[node].firstChild + childIndex(node, p);
    } while (tree_[node].firstChild >= 0);
    return node;
}

}  // namespace ears
