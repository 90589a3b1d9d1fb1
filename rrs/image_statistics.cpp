#include "rrs/image_statistics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace ears {

namespace {
// Offset of the relative error's denominator (the authors' 0.01), so black pixels of the
// estimate do not give infinite errors.
constexpr double kRelativeOffset = 0.01;
// Floor of V in the image factor: an image that matches its estimate exactly (e.g. black)
// still yields a finite factor.
constexpr double kMinVariance = 1e-12;

using Entry = std::pair<double, double>;
// std::greater makes the heap a min-heap on the error: the front is the smallest kept.
constexpr auto kHeapOrder = std::greater<Entry>();
}  // namespace

Rgb relativeErrorScale(const Rgb& pixelEstimate) {
    const auto scale = [](float e) {
        return float(1.0 / (std::max(double(e), 0.0) + kRelativeOffset));
    };
    return Rgb(scale(pixelEstimate.r), scale(pixelEstimate.g), scale(pixelEstimate.b));
}

double squaredRelativeError(const Rgb& value, const Rgb& pixelEstimate, const Rgb& scale) {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
        const double d = (double(value[c]) - double(pixelEstimate[c])) * double(scale[c]);
        e += d * d;
    }
    return e / 3.0;
}

void ImageStatistics::Accumulator::addError(double squaredError, double cost) {
    // A NaN sample is the largest outlier of all: rejected first, never summed.
    if (std::isnan(squaredError)) squaredError = INFINITY;
    ++count_;
    push(squaredError, cost);
}

void ImageStatistics::Accumulator::push(double squaredError, double cost) {
    if (largest_.size() < keep_) {
        largest_.emplace_back(squaredError, cost);
        std::push_heap(largest_.begin(), largest_.end(), kHeapOrder);
        return;
    }
    if (keep_ > 0 && squaredError > largest_.front().first) {
        std::pop_heap(largest_.begin(), largest_.end(), kHeapOrder);
        std::swap(squaredError, largest_.back().first);
        std::swap(cost, largest_.back().second);
        std::push_heap(largest_.begin(), largest_.end(), kHeapOrder);
    }
    errorSum_ += squaredError;
    costSum_ += cost;
}

void ImageStatistics::Accumulator::clear() {
    errorSum_ = costSum_ = 0;
    count_ = 0;
    largest_.clear();
}

ImageStatistics::ImageStatistics(int outlierRejection)
    : outlierRejection_(std::max(outlierRejection, 0)), pass_(outlierRejection_) {}

void ImageStatistics::merge(Accumulator& acc) {
    std::lock_guard<std::mutex> lock(mutex_);
    pass_.errorSum_ += acc.errorSum_;
    pass_.costSum_ += acc.costSum_;
    pass_.count_ += acc.count_;
    for (const Entry& e : acc.largest_) pass_.push(e.first, e.second);
    acc.clear();
}

void ImageStatistics::endPass() {
    std::lock_guard<std::mutex> lock(mutex_);
    errorSum_ += pass_.errorSum_;
    costSum_ += pass_.costSum_;
    count_ += pass_.count_ - pass_.largest_.size();
    rejected_ += pass_.largest_.size();
    pass_.clear();
}

void ImageStatistics::beginIteration() {
    std::lock_guard<std::mutex> lock(mutex_);
    pass_.clear();
    errorSum_ = costSum_ = 0;
    count_ = rejected_ = 0;
}

IterationEstimate ImageStatistics::endIteration() {
    if (pass_.count_ > 0) endPass();
    std::lock_guard<std::mutex> lock(mutex_);
    IterationEstimate e;
    e.samples = count_;
    e.rejected = rejected_;
    if (count_ > 0) {
        e.variance = errorSum_ / double(count_);
        e.cost = costSum_ / double(count_);
        e.imageFactor = std::sqrt(e.cost / std::max(e.variance, kMinVariance));
        if (!std::isfinite(e.imageFactor)) e.imageFactor = last_.imageFactor;
    } else {
        e.imageFactor = last_.imageFactor;
    }
    last_ = e;
    return e;
}

double IterationMerger::weightOf(double spp, double variance) const {
    if (!weightByVariance_) return spp;
    // A zero or broken variance must not swamp (or zero) the combination.
    if (!(variance > kMinVariance) || !std::isfinite(variance)) variance = kMinVariance;
    return spp / variance;
}

void IterationMerger::add(const Image& mean, double spp, double variance) {
    if (!first_.empty() && (mean.width() != first_.width() || mean.height() != first_.height()))
        throw std::invalid_argument("IterationMerger: iteration images differ in resolution");
    if (first_.empty()) {
        first_ = mean;
        firstSpp_ = spp;
        sum_.assign(mean.pixels().size() * 3, 0.0);
        weights_.push_back(weightByVariance_ ? 0.0 : spp);
        return;
    }
    const double w = weightOf(spp, variance);
    const std::vector<Rgb>& px = mean.pixels();
    for (size_t i = 0; i < px.size(); ++i)
        for (int c = 0; c < 3; ++c) sum_[3 * i + c] += w * double(px[i][c]);
    weightSum_ += w;
    weights_.push_back(w);
    // Iteration 0 takes the variance of iteration 1, the first one measured against a
    // real pixel estimate.
    if (weights_.size() == 2 && weightByVariance_) weights_[0] = weightOf(firstSpp_, variance);
}

Image IterationMerger::merged() const {
    if (first_.empty()) return {};
    Image out(first_.width(), first_.height());
    const double w0 = weights_[0];
    const double total = weightSum_ + w0;
    const std::vector<Rgb>& first = first_.pixels();
    std::vector<Rgb>& px = out.pixels();
    for (size_t i = 0; i < px.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            // Only iteration 0 so far (its weight may still be 0): it is the image.
            const double v = total > 0 ? (sum_[3 * i + c] + w0 * double(first[i][c])) / total
                                       : double(first[i][c]);
            px[i][c] = static_cast<float>(v);
        }
    }
    return out;
}

std::vector<double> IterationMerger::weights() const { return weights_; }

}  // namespace ears
