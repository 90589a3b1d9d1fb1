#include "rrs/image_factor_control.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "rrs/image_statistics.h"

namespace ears {

FactorDecision ImageFactorControl::update(const IterationEstimate& e, double used,
                                          bool pretraining) {
    FactorDecision d;
    const double proposed = e.imageFactor;
    const bool measured = e.cost > 0 && e.variance > 0 && std::isfinite(proposed) && proposed > 0;
    if (mode_ == FactorControl::Paper || pretraining || !(used > 0)) {
        d.next = measured ? proposed : (used > 0 ? used : 1.0);
        return d;
    }
    if (!measured) {
        d.next = used;
        return d;
    }
    const double efficiency = 1.0 / (e.cost * e.variance);
    const double error = e.varianceRelativeError;
    if (haveBest_ && used == bestFactor_) {
        // A new measurement of the best factor itself (after a return to it): it replaces
        // the old one, since the pixel estimate and the cache have moved on since, and the
        // step goes on from it. Without this, one lucky early measurement would hold the
        // factor forever.
        bestEfficiency_ = efficiency;
        bestRelativeError_ = error;
    } else if (haveBest_) {
        // Two standard errors of the difference, relative to the best efficiency.
        const double margin =
            2.0 * std::sqrt(error * error + bestRelativeError_ * bestRelativeError_);
        if (efficiency < bestEfficiency_ * (1.0 - std::min(margin, 0.9))) {
            d.next = bestFactor_;
            d.rejected = true;
            return d;
        }
    }
    if (!haveBest_ || efficiency >= bestEfficiency_) {
        haveBest_ = true;
        bestEfficiency_ = efficiency;
        bestRelativeError_ = error;
        bestFactor_ = used;
    }
    d.next = std::exp((1.0 - damping_) * std::log(used) + damping_ * std::log(proposed));
    return d;
}

FactorControl parseFactorControl(const std::string& name) {
    if (name == "guarded") return FactorControl::Guarded;
    if (name == "paper") return FactorControl::Paper;
    throw InputError("--factor-control: expected guarded or paper, got '" + name + "'");
}

const char* factorControlName(FactorControl mode) {
    return mode == FactorControl::Paper ? "paper" : "guarded";
}

}  // namespace ears
