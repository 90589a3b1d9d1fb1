#include "rrs/cached_learning_policy.h"

namespace ears {

CacheParams cacheParamsFrom(const RrsParams& params) {
    CacheParams c;
    c.bounds = params.sceneBounds;
    c.usableThreshold = params.usableThreshold;
    c.splitThreshold = params.splitThreshold;
    c.memoryCapBytes = params.memoryCapBytes;
    c.historyWeight = params.cacheHistoryWeight;
    c.withinVertexVariance = params.withinVertexVariance;
    return c;
}

namespace {
// The cache of one policy: the EARS decision table only for EARS, and the within-vertex
// sums only where a splitting factor reads them (EARS-RRS: ADRRS reads the mean, EARS-RR
// only the roulette factor), since they cost memory and work at every split vertex.
CacheParams forPolicy(CacheParams c, bool allowSplitting, bool earsDecisions) {
    c.earsDecisions = earsDecisions;
    c.withinVertexVariance = c.withinVertexVariance && allowSplitting && earsDecisions;
    return c;
}
}  // namespace

CachedLearningPolicy::CachedLearningPolicy(const RrsParams& params, bool allowSplitting,
                                           bool earsDecisions)
    : params_(params),
      allowSplitting_(allowSplitting),
      clamp_{params.splittingMin, params.splittingMax},
      classic_(params.rrDepth, params.classicMaxSurvival),
      cache_(forPolicy(cacheParamsFrom(params), allowSplitting, earsDecisions)),
      pretraining_(params.pretrainIterations > 0) {
    usesAlbedo_ = pretraining_;
}

void CachedLearningPolicy::beginIteration(int iteration) {
    pretraining_ = iteration < params_.pretrainIterations;
    usesAlbedo_ = pretraining_;  // classic RR reads the albedo
}

void CachedLearningPolicy::endIteration(double) { cache_.rebuild(); }

}  // namespace ears
