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
    errorSqSum_ += squaredError * squaredError;
    costSum_ += cost;
}

void ImageStatistics::Accumulator::clear() {
    errorSum_ = errorSqSum_ = costSum_ = 0;
    count_ = 0;
    largest_.clear();
}

ImageStatistics::ImageStatistics(double outlierRejection)
    : outlierRejection_(std::isfinite(outlierRejection) ? std::max(outlierRejection, 0.0) : 0.0),
      keep_(int(std::ceil(outlierRejection_))),
      pass_(keep_) {}

void ImageStatistics::merge(Accumulator& acc) {
    std::lock_guard<std::mutex> lock(mutex_);
    pass_.errorSum_ += acc.errorSum_;
    pass_.errorSqSum_ += acc.errorSqSum_;
    pass_.costSum_ += acc.costSum_;
    pass_.count_ += acc.count_;
    for (const Entry& e : acc.largest_) pass_.push(e.first, e.second);
    acc.clear();
}

void ImageStatistics::endPass() {
    std::lock_guard<std::mutex> lock(mutex_);
    rejectionCredit_ += outlierRejection_;
    const size_t drop = std::min(pass_.largest_.size(), size_t(std::floor(rejectionCredit_)));
    // Whole samples a short pass could not give up are forgiven, not carried over.
    rejectionCredit_ -= std::floor(rejectionCredit_);
    // The kept heap's smallest entries go back into the sums; the `drop` largest leave.
    std::sort_heap(pass_.largest_.begin(), pass_.largest_.end(), kHeapOrder);  // descending
    for (size_t i = drop; i < pass_.largest_.size(); ++i) {
        const double e = pass_.largest_[i].first;
        pass_.errorSum_ += e;
        pass_.errorSqSum_ += e * e;
        pass_.costSum_ += pass_.largest_[i].second;
    }
    errorSum_ += pass_.errorSum_;
    errorSqSum_ += pass_.errorSqSum_;
    costSum_ += pass_.costSum_;
    count_ += pass_.count_ - drop;
    rejected_ += drop;
    pass_.clear();
}

void ImageStatistics::beginIteration() {
    std::lock_guard<std::mutex> lock(mutex_);
    pass_.clear();
    errorSum_ = errorSqSum_ = costSum_ = 0;
    count_ = rejected_ = 0;
}

IterationEstimate ImageStatistics::endIteration() {
    if (pass_.count_ > 0) endPass();
    std::lock_guard<std::mutex> lock(mutex_);
    IterationEstimate e;
    e.samples = count_;
    e.rejected = rejected_;
    if (count_ > 0) {
        const double n = double(count_);
        e.variance = errorSum_ / n;
        e.cost = costSum_ / n;
        if (count_ > 1 && e.variance > 0) {
            const double spread = std::max(errorSqSum_ / n - e.variance * e.variance, 0.0);
            e.varianceRelativeError = std::sqrt(spread / (n - 1)) / e.variance;
        }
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

void IterationMerger::accumulate(const Image& mean, double weight) {
    const std::vector<Rgb>& px = mean.pixels();
    if (sum_.empty()) sum_.assign(px.size() * 3, 0.0);
    for (size_t i = 0; i < px.size(); ++i)
        for (int c = 0; c < 3; ++c) sum_[3 * i + c] += weight * double(px[i][c]);
    weightSum_ += weight;
}

void IterationMerger::add(const Image& mean, double spp, double variance) {
    if (weights_.empty()) {
        width_ = mean.width();
        height_ = mean.height();
    } else if (mean.width() != width_ || mean.height() != height_) {
        throw std::invalid_argument("IterationMerger: iteration images differ in resolution");
    }
    const size_t index = weights_.size();
    if (!weightByVariance_) {
        accumulate(mean, spp);
        weights_.push_back(spp);
        return;
    }
    if (index == 0) {
        first_ = mean;
        firstSpp_ = spp;
        weights_.push_back(spp);
    } else if (index == 1) {
        second_ = mean;
        secondSpp_ = spp;
        varianceOfIterationOne_ = variance;
        weights_.push_back(spp);
    } else if (index == 2) {
        // V_1 weights iterations 0 and 2, V_2 iteration 1.
        weights_[0] = weightOf(firstSpp_, varianceOfIterationOne_);
        weights_[1] = weightOf(secondSpp_, variance);
        weights_.push_back(weightOf(spp, varianceOfIterationOne_));
        accumulate(first_, weights_[0]);
        accumulate(second_, weights_[1]);
        accumulate(mean, weights_[2]);
        second_ = Image();
    } else {
        weights_.push_back(weightOf(spp, previousVariance_));
        accumulate(mean, weights_.back());
    }
    previousVariance_ = variance;
}

Image IterationMerger::merged() const {
    if (weights_.empty()) return {};
    const bool pending = weightByVariance_ && weights_.size() <= 2;
    Image out(width_, height_);
    std::vector<Rgb>& px = out.pixels();
    if (pending) {
        // spp-weighted until the neighbouring variances exist.
        const double total = firstSpp_ + (second_.empty() ? 0.0 : secondSpp_);
        for (size_t i = 0; i < px.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                double v = firstSpp_ * double(first_.pixels()[i][c]);
                if (!second_.empty()) v += secondSpp_ * double(second_.pixels()[i][c]);
                px[i][c] = static_cast<float>(total > 0 ? v / total : first_.pixels()[i][c]);
            }
        return out;
    }
    for (size_t i = 0; i < px.size(); ++i)
        for (int c = 0; c < 3; ++c)
            px[i][c] = static_cast<float>(weightSum_ > 0 ? sum_[3 * i + c] / weightSum_ : 0.0);
    return out;
}

}  // namespace ears
