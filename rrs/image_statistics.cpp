#include "rrs/image_statistics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "core/error.h"

namespace ears {

namespace {
// Offset of the authors' relative error's denominator, so black pixels of the estimate do
// not give infinite errors.
constexpr double kRelativeOffset = 0.01;
// The epsilon of the relative MSE, (I - R)^2 / (R^2 + epsilon) (render/image_metrics.h).
constexpr double kRelmseEpsilon = 1e-2;
// Floor of V in the image factor: an image that matches its estimate exactly (e.g. black)
// still yields a finite factor.
constexpr double kMinVariance = 1e-12;

using Entry = std::pair<double, double>;
// std::greater makes the heap a min-heap on the error: the front is the smallest kept.
constexpr auto kHeapOrder = std::greater<Entry>();
}  // namespace

Rgb relativeErrorScale(const Rgb& pixelEstimate, RelativeError form) {
    const auto scale = [form](float e) {
        const double v = std::max(double(e), 0.0);
        return float(form == RelativeError::Offset ? 1.0 / (v + kRelativeOffset)
                                                   : 1.0 / std::sqrt(v * v + kRelmseEpsilon));
    };
    return Rgb(scale(pixelEstimate.r), scale(pixelEstimate.g), scale(pixelEstimate.b));
}

RelativeError parseRelativeError(const std::string& name) {
    if (name == "relmse") return RelativeError::Relmse;
    if (name == "offset") return RelativeError::Offset;
    throw InputError("--relative-error: expected relmse or offset, got '" + name + "'");
}

const char* relativeErrorName(RelativeError form) {
    return form == RelativeError::Offset ? "offset" : "relmse";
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

IterationEstimate ImageStatistics::endIteration(const ProcessGroup& group, double sampleOverhead) {
    if (pass_.count_ > 0) endPass();
    std::lock_guard<std::mutex> lock(mutex_);
    if (group.distributed()) {
        double sums[] = {errorSum_, errorSqSum_, costSum_, double(count_), double(rejected_)};
        group.sum(sums);
        errorSum_ = sums[0];
        errorSqSum_ = sums[1];
        costSum_ = sums[2];
        count_ = size_t(sums[3]);
        rejected_ = size_t(sums[4]);
    }
    IterationEstimate e;
    e.samples = count_;
    e.rejected = rejected_;
    if (count_ > 0) {
        const double n = double(count_);
        e.variance = errorSum_ / n;
        e.sampleOverhead = std::isfinite(sampleOverhead) ? std::max(sampleOverhead, 0.0) : 0.0;
        e.cost = costSum_ / n + e.sampleOverhead;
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

void IterationMerger::add(const Image& mean, double spp, double variance, bool pretraining,
                          double varianceRelativeError) {
    if (iterations_.empty()) {
        width_ = mean.width();
        height_ = mean.height();
    } else if (mean.width() != width_ || mean.height() != height_) {
        throw std::invalid_argument("IterationMerger: iteration images differ in resolution");
    }
    const int k = weightByVariance_ && !pretraining ? 1 : 0;
    Class& c = classes_[k];
    const std::vector<Rgb>& px = mean.pixels();
    if (c.sum.empty()) c.sum.assign(px.size() * 3, 0.0);
    for (size_t i = 0; i < px.size(); ++i)
        for (int ch = 0; ch < 3; ++ch) c.sum[3 * i + ch] += spp * double(px[i][ch]);
    c.spp += spp;
    // Iteration 0's V is measured against the constant first estimate: left out. A broken
    // V must not enter the pool.
    if (!iterations_.empty() && std::isfinite(variance) && variance > 0) {
        c.varianceSum += spp * variance;
        c.varianceSpp += spp;
        // An unknown error counts as imprecise.
        const double r = std::isfinite(varianceRelativeError) ? varianceRelativeError : 1e30;
        c.varianceErrorSq += (spp * r * variance) * (spp * r * variance);
    }
    iterations_.push_back({spp, k});
}

double IterationMerger::pooledVariance(int k) const {
    const Class& c = classes_[k];
    if (c.varianceSpp > 0) return std::max(c.varianceSum / c.varianceSpp, kMinVariance);
    const Class& o = classes_[1 - k];
    if (o.varianceSpp > 0) return std::max(o.varianceSum / o.varianceSpp, kMinVariance);
    return 0;
}

bool IterationMerger::weighsByVariance() const {
    if (!weightByVariance_) return false;
    for (const Class& c : classes_) {
        if (c.spp == 0) continue;  // an empty class needs no weight
        if (!(c.varianceSpp > 0)) return false;
        const double v = c.varianceSum / c.varianceSpp;
        const double se = std::sqrt(c.varianceErrorSq) / c.varianceSpp;
        if (!(v > 0) || !(se / v <= kMaxPooledVarianceError)) return false;
    }
    return true;
}

bool IterationMerger::dropsPretraining() const {
    return weightByVariance_ && !weighsByVariance() && classes_[0].spp > 0 &&
           classes_[1].spp >= kLearningSppToDropPretraining * classes_[0].spp;
}

double IterationMerger::classWeight(int k) const {
    if (!weighsByVariance()) return k == 0 && dropsPretraining() ? 0.0 : 1.0;
    const double v = pooledVariance(k);
    return v > 0 ? 1.0 / v : 1.0;
}

std::vector<double> IterationMerger::weights() const {
    std::vector<double> w;
    for (const Entry& e : iterations_) w.push_back(e.spp * classWeight(e.cls));
    return w;
}

Image IterationMerger::merged() const {
    if (iterations_.empty()) return {};
    Image out(width_, height_);
    std::vector<Rgb>& px = out.pixels();
    double total = 0;
    for (int k = 0; k < 2; ++k) total += classes_[k].spp * classWeight(k);
    for (size_t i = 0; i < px.size(); ++i)
        for (int ch = 0; ch < 3; ++ch) {
            double v = 0;
            for (int k = 0; k < 2; ++k)
                if (!classes_[k].sum.empty()) v += classes_[k].sum[3 * i + ch] * classWeight(k);
            px[i][ch] = static_cast<float>(total > 0 ? v / total : 0.0);
        }
    return out;
}

}  // namespace ears
