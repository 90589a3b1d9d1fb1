#include "rrs/per_kind_policy.h"

namespace ears {

PerKindPolicy::PerKindPolicy(std::unique_ptr<RrsPolicy> surface, std::unique_ptr<RrsPolicy> medium)
    : surface_(std::move(surface)), medium_(std::move(medium)) {
    learns_ = surface_->learns() || medium_->learns();
    updateFlags();
}

void PerKindPolicy::updateFlags() {
    // The flag tells the integrator to evaluate a surface vertex's BSDF albedo; medium
    // vertices always know theirs (sigma_s / sigma_t).
    usesAlbedo_ = surface_->usesAlbedo();
}

void PerKindPolicy::beginIteration(int iteration) {
    surface_->beginIteration(iteration);
    medium_->beginIteration(iteration);
    updateFlags();
}

void PerKindPolicy::endIteration(double imageFactor) {
    // The policy that owns the shared cache rebuilds it; the other only takes the factor.
    surface_->endIteration(imageFactor);
    medium_->endIteration(imageFactor);
}

const StatisticsCache* PerKindPolicy::statisticsCache() const {
    if (const StatisticsCache* c = surface_->statisticsCache()) return c;
    return medium_->statisticsCache();
}

}  // namespace ears
