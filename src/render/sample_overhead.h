// The fixed cost of a camera sample, in the cost model's units, measured while rendering
// (`--cost time`).
//
// EARS' image factor sqrt(C / V) weighs the image's mean cost per camera sample C against
// its variance. The counted cost (rays, plus tracking work with `--cost work`) prices a
// camera sample that ends at its first vertex at one ray, but such a sample also pays for
// its random numbers, filter sample, camera ray set-up, first-hit shading and film update.
// Where rays are cheap (small scenes, homogeneous fog) that fixed part is as large as
// several rays, so C is underestimated, the image factor comes out too small, and the fixed
// point roulettes too much and splits too little. The vertices' own subtree costs do not
// hold the fixed part, so only C needs it.
//
// The meter times every `stride`-th camera sample with the CPU's cycle counter and fits
// time = a + b cost by least squares over those samples, leaving out the ones more than
// eight times slower than the median of samples of similar cost (bins of whole cost groups
// in cost order): the few that a preemption or an interrupt made thousands of times
// slower. a / b is the fixed cost in cost units; it depends on the
// machine and the scene, and timing makes it differ slightly from run to run (so
// `--cost time` renders are not reproducible bit for bit, unlike `rays`).
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

#include "core/process_group.h"
#include "core/rng.h"

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#else
#include <chrono>
#endif

namespace ears {

struct TimedSample {
    float cost = 0;   // the camera sample's counted cost (cost model units)
    float ticks = 0;  // its time, in cycle-counter ticks
};

// The cheapest monotonic clock there is: the time-stamp counter on x86 (a constant rate on
// every CPU of the last fifteen years), steady_clock nanoseconds elsewhere. Only ratios of
// its readings are used.
inline uint64_t cycleCount() {
#if defined(__x86_64__) || defined(__i386__)
    return __rdtsc();
#else
    return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count());
#endif
}

// The intercept a / b of time = a + b cost, in cost units: the fit above, with the
// preempted samples judged within up to `bins` bins of about equal count. 0 when it is
// undefined or not positive (fewer than kMinSamples samples, a single cost value, a slope
// or an intercept <= 0).
double fixedSampleCost(std::vector<TimedSample> samples, int bins = 32);

class SampleOverheadMeter {
public:
    static constexpr size_t kMinSamples = 1000;
    // The most samples an iteration keeps, a uniform random subset of those timed (a
    // reservoir, so that a long iteration on a large image is not represented by its first
    // tiles alone): the fit's error is then far below its change between iterations, and
    // sorting them costs a few milliseconds per iteration.
    static constexpr size_t kMaxSamples = size_t(1) << 16;
    // The share of camera samples timed: one in `stride` (two counter reads each).
    explicit SampleOverheadMeter(int stride = 4) : stride_(stride < 1 ? 1 : stride) {}

    int stride() const { return stride_; }
    // Thread-safe; call once per tile. Offers `local`'s samples to the reservoir and clears
    // it.
    void merge(std::vector<TimedSample>& local);
    // The iteration's fixed cost per camera sample (fixedSampleCost), and starts the next.
    // On several processes each fits its own samples and all take the mean, so every
    // process decides with the same value.
    double endIteration(const ProcessGroup& group = singleProcess());
    double last() const { return last_; }

private:
    int stride_;
    std::mutex mutex_;
    std::vector<TimedSample> samples_;  // the reservoir
    uint64_t offered_ = 0;              // samples offered in this iteration
    Pcg32 rng_;                         // picks what the reservoir keeps
    double last_ = 0;
};

}  // namespace ears
