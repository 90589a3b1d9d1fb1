#include "render/sample_overhead.h"

#include <algorithm>
#include <cmath>

namespace ears {

namespace {

// A sample this much slower than its bin's median was preempted or interrupted: what it
// waited for is not the cost of the sample.
constexpr float kOutlierFactor = 8.0f;

}  // namespace

double fixedSampleCost(std::vector<TimedSample> samples, int bins) {
    std::erase_if(samples, [](const TimedSample& s) {
        return !std::isfinite(s.cost) || !std::isfinite(s.ticks) || s.cost < 0 || s.ticks < 0;
    });
    if (samples.size() < SampleOverheadMeter::kMinSamples || bins < 2) return 0;
    // Sorted by cost, ties by time: the bins, and so the fit, do not depend on the order
    // in which threads merged their samples.
    std::sort(samples.begin(), samples.end(), [](const TimedSample& a, const TimedSample& b) {
        return a.cost < b.cost || (a.cost == b.cost && a.ticks < b.ticks);
    });
    if (samples.front().cost == samples.back().cost) return 0;

    // Bins of about equal count in cost order, each of whole groups of equal cost (so that
    // no bin's share of a cost depends on the noise of its times). A bin's median time sets
    // what counts as preempted within it; every other sample enters the least squares.
    const size_t n = samples.size(), k = std::min(size_t(bins), n);
    std::vector<float> ticks;
    double m = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t begin = 0; begin < n;) {
        const size_t bin = begin * k / n;
        size_t end = std::max(begin + 1, (bin + 1) * n / k);
        while (end < n && samples[end].cost == samples[end - 1].cost) ++end;
        ticks.clear();
        for (size_t j = begin; j < end; ++j) ticks.push_back(samples[j].ticks);
        std::nth_element(ticks.begin(), ticks.begin() + long(ticks.size() / 2), ticks.end());
        const float limit = kOutlierFactor * ticks[ticks.size() / 2];
        for (size_t j = begin; j < end; ++j)
            if (samples[j].ticks <= limit) {
                const double x = samples[j].cost, y = samples[j].ticks;
                m += 1;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
        begin = end;
    }
    const double spread = sxx - sx * sx / m;
    if (!(spread > 0)) return 0;
    const double slope = (sxy - sx * sy / m) / spread;
    const double intercept = (sy - slope * sx) / m;
    if (!(slope > 0) || !(intercept > 0)) return 0;
    const double fixed = intercept / slope;
    return std::isfinite(fixed) ? fixed : 0;
}

void SampleOverheadMeter::merge(std::vector<TimedSample>& local) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const TimedSample& s : local) {
        // Reservoir sampling: the i-th sample offered replaces a random kept one with
        // probability kMaxSamples / i, so every sample is kept with the same probability.
        ++offered_;
        if (samples_.size() < kMaxSamples) {
            samples_.push_back(s);
        } else {
            const uint64_t j = uint64_t(rng_.nextDouble() * double(offered_));
            if (j < kMaxSamples) samples_[size_t(j)] = s;
        }
    }
    local.clear();
}

double SampleOverheadMeter::endIteration(const ProcessGroup& group) {
    std::lock_guard<std::mutex> lock(mutex_);
    double fit[] = {fixedSampleCost(std::move(samples_)), 1.0};
    samples_.clear();
    offered_ = 0;
    group.sum(fit);
    last_ = fit[0] / fit[1];
    return last_;
}

}  // namespace ears
