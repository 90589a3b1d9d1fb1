// What the learning policies (ADRRS, EARS) share: the statistics cache they splat into at
// every smooth vertex and rebuild after each iteration, the classic RR they answer with
// during pre-training, and the clamp of their factors. A subclass supplies only its
// decision from the cached bin estimate.
#pragma once

#include "rrs/fixed_point.h"
#include "rrs/policy.h"
#include "rrs/rrs_params.h"
#include "rrs/statistics_cache.h"

namespace ears {

// The cache parameters from the RRS parameters.
CacheParams cacheParamsFrom(const RrsParams& params);

class CachedLearningPolicy : public RrsPolicy {
public:
    // `earsDecisions`: the cache also keeps the compact EARS decision table (BinDecision).
    CachedLearningPolicy(const RrsParams& params, bool allowSplitting, bool earsDecisions);

    bool learns() const override { return true; }
    bool needsPixelEstimate() const override { return true; }
    // Splats the vertex into its bin (reusing the slot factor() looked up, if any).
    // This and prepareVertex() are inline, for integrators specialised on a final subclass.
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override {
        // Delta vertices never get a factor, so their statistics would never be read.
        if (!ctx.smooth) return;
        if (ctx.cacheSlot >= 0)
            cache_.splatAt(size_t(ctx.cacheSlot), lrSum, lrSumSq, cost, n);
        else
            cache_.splat(ctx.kind, ctx.position, ctx.direction, lrSum, lrSumSq, cost, n);
    }
    // Finds the vertex's cache slot and prefetches what the decision there reads (not
    // while pre-training, when decisions do not read it); factor() and record() reuse the
    // slot.
    int64_t prepareVertex(VertexKind kind, const Vec3& position,
                          const Vec3& direction) const override {
        const size_t slot = cache_.slotOf(kind, position, direction);
        if (!pretraining_) cache_.prefetchForDecision(slot);
        return int64_t(slot);
    }
    void beginIteration(int iteration) override;
    void endIteration(double imageFactor) override;
    bool pretraining() const override { return pretraining_; }

    const StatisticsCache* statisticsCache() const override { return &cache_; }
    const StatisticsCache& cache() const { return cache_; }

protected:
    // The bin estimate of the vertex, remembering its cache slot for record().
    const BinEstimate& lookup(const VertexContext& ctx) const {
        return cache_.estimateAt(slotOf(ctx));
    }
    // The same for the compact EARS table (earsDecisions).
    const BinDecision& lookupDecision(const VertexContext& ctx) const {
        return cache_.decisionAt(slotOf(ctx));
    }
    size_t slotOf(const VertexContext& ctx) const {
        if (ctx.cacheSlot < 0)
            ctx.cacheSlot = int64_t(cache_.slotOf(ctx.kind, ctx.position, ctx.direction));
        return size_t(int64_t(ctx.cacheSlot));
    }

    RrsParams params_;
    bool allowSplitting_;
    RrsClamp clamp_;
    ClassicRrPolicy classic_;
    StatisticsCache cache_;
    bool pretraining_ = true;
};

}  // namespace ears
