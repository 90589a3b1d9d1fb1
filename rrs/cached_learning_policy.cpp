#include "rrs/cached_learning_policy.h"

namespace ears {

CacheParams cacheParamsFrom(const RrsParams& params) {
    CacheParams c;
    c.bounds = params.sceneBounds;
    c.mediumBounds = params.mediaBounds;
    c.mediumVertices = params.mediumVertices;
    c.usableThreshold = params.usableThreshold;
    c.splitThreshold = params.splitThreshold;
    c.memoryCapBytes = params.memoryCapBytes;
    c.historyWeight = params.cacheHistoryWeight;
    c.withinVertexVariance = params.withinVertexVariance;
    c.minDecisionSamples = params.minDecisionSamples;
    c.earlyUseMinSamples = params.earlyUseMinSamples;
    // A scene without media has no medium node to pool: it pays neither the memory nor the
    // scoring.
    c.adaptiveMediumPooling = params.adaptiveMediumPooling && params.mediumVertices;
    return c;
}

CacheParams cacheParamsFor(const RrsParams& params, bool allowSplitting, bool earsDecisions) {
    CacheParams c = cacheParamsFrom(params);
    c.earsDecisions = earsDecisions;
    c.withinVertexVariance = c.withinVertexVariance && allowSplitting && earsDecisions;
    return c;
}

CachedLearningPolicy::CachedLearningPolicy(const RrsParams& params, bool allowSplitting,
                                           bool earsDecisions)
    : CachedLearningPolicy(
          params, allowSplitting,
          std::make_shared<StatisticsCache>(cacheParamsFor(params, allowSplitting, earsDecisions)),
          true) {}

CachedLearningPolicy::CachedLearningPolicy(const RrsParams& params, bool allowSplitting,
                                           std::shared_ptr<StatisticsCache> shared, bool rebuilds)
    : params_(params),
      allowSplitting_(allowSplitting),
      clamp_{params.splittingMin, params.splittingMax},
      classic_(params.rrDepth, params.classicMaxSurvival),
      cache_(std::move(shared)),
      rebuildsCache_(rebuilds),
      pretraining_(params.pretrainIterations > 0) {
    usesAlbedo_ = pretraining_;
}

void CachedLearningPolicy::beginIteration(int iteration) {
    pretraining_ = iteration < params_.pretrainIterations;
    usesAlbedo_ = pretraining_;  // classic RR reads the albedo
}

void CachedLearningPolicy::endIteration(double) {
    if (rebuildsCache_) cache_->rebuild();
}

}  // namespace ears
