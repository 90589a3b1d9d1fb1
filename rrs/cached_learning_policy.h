// What the learning policies (ADRRS, EARS) share: the statistics cache they splat into at
// every smooth vertex and rebuild after each iteration, the classic RR they answer with
// during pre-training, and the clamp of their factors. A subclass supplies only its
// decision from the cached bin estimate.
#pragma once

#include <memory>

#include "rrs/fixed_point.h"
#include "rrs/policy.h"
#include "rrs/rrs_params.h"
#include "rrs/statistics_cache.h"
#include "rrs/weight_window.h"

namespace ears {

// The cache parameters from the RRS parameters.
CacheParams cacheParamsFrom(const RrsParams& params);
// The same for the cache of a policy: the EARS decision table only where an EARS policy
// reads it, and the within-vertex sums only where a splitting factor reads them (EARS-RRS:
// ADRRS reads the mean, EARS-RR only the roulette factor), since they cost memory and work
// at every split vertex.
CacheParams cacheParamsFor(const RrsParams& params, bool allowSplitting, bool earsDecisions);

class CachedLearningPolicy : public RrsPolicy {
public:
    // `earsDecisions`: the cache also keeps the compact EARS decision table (BinDecision).
    CachedLearningPolicy(const RrsParams& params, bool allowSplitting, bool earsDecisions);
    // A policy for one vertex kind of a per-kind pair (rrs/per_kind_policy.h) that splats into
    // and decides from `shared`, the cache of the pair. Only the policy with `rebuilds`
    // rebuilds it after an iteration, so both kinds' statistics live in one tree under one
    // memory cap.
    CachedLearningPolicy(const RrsParams& params, bool allowSplitting,
                         std::shared_ptr<StatisticsCache> shared, bool rebuilds);

    bool learns() const override { return true; }
    bool needsPixelEstimate() const override { return true; }
    // Splats the vertex into its bin (reusing the slot factor() looked up, if any).
    // This and prepareVertex() are inline, for integrators specialised on a final subclass.
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override {
        // Delta vertices never get a factor, so their statistics would never be read.
        if (!ctx.smooth) return;
        if (ctx.cacheSlot >= 0)
            cache_->splatAt(size_t(ctx.cacheSlot), lrSum, lrSumSq, cost, n);
        else
            cache_->splat(ctx.kind, ctx.position, ctx.direction, lrSum, lrSumSq, cost, n,
                          ctx.directionResolution);
    }
    // Finds the vertex's cache slot and prefetches what the decision there reads (not
    // while pre-training, when decisions do not read it); factor() and record() reuse the
    // slot.
    int64_t prepareVertex(VertexKind kind, const Vec3& position, const Vec3& direction,
                          int directionResolution) const override {
        const size_t slot = cache_->slotOf(kind, position, direction, directionResolution);
        if (!pretraining_) cache_->prefetchForDecision(slot);
        return int64_t(slot);
    }
    // Past pre-training, both learning methods roulette shadow walks relative to the pixel
    // at the ADRRS weight window's lower edge (docs/rrs.md, "Shadow walks roulette
    // relative to the pixel"). EARS' own
    // fixed point does not price a shadow walk (its cost model charges the ray, not the
    // lookups still to come under the rays model), so it borrows the window's edge.
    float shadowRouletteEdge(VertexKind) const override {
        return pretraining_ ? 0.0f : float(WeightWindow{}.lower);
    }
    void beginIteration(int iteration) override;
    void endIteration(double imageFactor) override;
    bool pretraining() const override { return pretraining_; }

    const StatisticsCache* statisticsCache() const override { return cache_.get(); }
    void shareStatistics(const ProcessGroup* group) override { cache_->shareWith(group); }
    const StatisticsCache& cache() const { return *cache_; }
    const std::shared_ptr<StatisticsCache>& sharedCache() const { return cache_; }

protected:
    // The bin estimate of the vertex, remembering its cache slot for record().
    const BinEstimate& lookup(const VertexContext& ctx) const {
        return cache_->estimateAt(slotOf(ctx));
    }
    // The same for the compact EARS table (earsDecisions).
    const BinDecision& lookupDecision(const VertexContext& ctx) const {
        return cache_->decisionAt(slotOf(ctx));
    }
    size_t slotOf(const VertexContext& ctx) const {
        if (ctx.cacheSlot < 0)
            ctx.cacheSlot = int64_t(
                cache_->slotOf(ctx.kind, ctx.position, ctx.direction, ctx.directionResolution));
        return size_t(int64_t(ctx.cacheSlot));
    }

    RrsParams params_;
    bool allowSplitting_;
    RrsClamp clamp_;
    ClassicRrPolicy classic_;
    std::shared_ptr<StatisticsCache> cache_;
    bool rebuildsCache_ = true;
    bool pretraining_ = true;
};

}  // namespace ears
