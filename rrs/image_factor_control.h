// The image factor sqrt(C / V) of the EARS fixed point, guarded so that learning cannot run
// away (issue 9, part 0).
//
// The paper takes each iteration's sqrt(C / V) as the next iteration's factor. That step has
// no guard against feedback: where the cache underestimates rare bright paths (a volumetric
// caustic: medium vertex, phase sample, glass, light), lower factors roulette those paths
// harder, V grows, sqrt(C / V) falls and the factors fall further, so the measured
// efficiency 1 / (C V) can drop iteration after iteration. Each iteration measures that
// efficiency under the factor it used, so the control uses it:
//  * the step is damped in log space: next = used^(1 - a) * proposed^a (a = 1/2), which has
//    the paper's fixed point and halves any oscillation or feedback;
//  * an iteration that was less efficient than the best learning iteration so far, by more
//    than two standard errors of the two measurements (from V's sampling error), is
//    rejected: the next iteration returns to the best iteration's factor, whose
//    efficiency that iteration then measures anew (the newer measurement replaces the old
//    one, so an early lucky measurement cannot hold the factor).
// So the factor in use is never one that measurably lowered efficiency below the best seen.
// Pre-training iterations (classic RR) only propose: their efficiency is that of another
// method. `--factor-control paper` keeps the authors' undamped step for A/B runs.
#pragma once

#include <string>

namespace ears {

struct IterationEstimate;

enum class FactorControl { Guarded, Paper };

struct FactorDecision {
    double next = 1;        // the factor the next iteration uses
    bool rejected = false;  // the iteration was measurably worse than the best: reverted
};

class ImageFactorControl {
public:
    explicit ImageFactorControl(FactorControl mode = FactorControl::Guarded, double damping = 0.5)
        : mode_(mode), damping_(damping) {}

    // After an iteration that used factor `used` (ignored while pre-training) and measured
    // `estimate`: the factor of the next iteration.
    FactorDecision update(const IterationEstimate& estimate, double used, bool pretraining);

    double bestEfficiency() const { return bestEfficiency_; }
    double bestFactor() const { return bestFactor_; }

private:
    FactorControl mode_;
    double damping_;
    double bestEfficiency_ = 0, bestRelativeError_ = 0, bestFactor_ = 1;
    bool haveBest_ = false;
};

// "guarded" or "paper"; throws InputError naming both otherwise.
FactorControl parseFactorControl(const std::string& name);
const char* factorControlName(FactorControl mode);

}  // namespace ears
