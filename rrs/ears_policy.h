// EARS (Rath et al. 2022): efficiency-aware Russian roulette and splitting. The factor at a
// vertex is one fixed-point step (rrs/fixed_point.h) from the relative prefix weight, the
// cached local variance/second moment over cost of the vertex's bin, and the image factor
// sqrt(C / V) of the last finished iteration.
#pragma once

#include <memory>

#include "rrs/fixed_point.h"
#include "rrs/policy.h"
#include "rrs/rrs_params.h"
#include "rrs/statistics_cache.h"

namespace ears {

class EarsPolicy final : public RrsPolicy {
public:
    // allowSplitting = true: "ears-rrs"; false: "ears-rr" (factors capped at 1).
    EarsPolicy(const RrsParams& params, bool allowSplitting);

    std::string name() const override { return allowSplitting_ ? "ears-rrs" : "ears-rr"; }
    // From earsStartDepth, at smooth vertices; 1 where the bin holds no samples yet.
    float factor(const VertexContext& ctx) const override;
    bool learns() const override { return true; }
    bool needsPixelEstimate() const override { return true; }
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override;
    void beginIteration(int iteration) override;
    void endIteration(double imageFactor) override;
    bool pretraining() const override { return pretraining_; }

    const StatisticsCache* statisticsCache() const override { return &cache_; }
    const StatisticsCache& cache() const { return cache_; }
    double imageFactor() const { return imageFactor_; }

private:
    RrsParams params_;
    bool allowSplitting_;
    RrsClamp clamp_;
    ClassicRrPolicy classic_;
    StatisticsCache cache_;
    double imageFactor_ = 1.0;
    bool pretraining_ = true;
};

// Shared by the learning policies: the cache parameters from the RRS parameters.
CacheParams cacheParamsFrom(const RrsParams& params);

}  // namespace ears
