// The global estimates of EARS (Rath et al. 2022, Sec. 5.2): the image's mean relative
// variance V and mean cost per camera sample C, estimated against the pixel estimate,
// with outlier rejection, giving the image factor sqrt(C / V) of the fixed point.
#pragma once

#include <cmath>
#include <cstddef>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"
#include "core/process_group.h"
#include "core/rgb.h"

namespace ears {

// How a camera sample's error is made relative to its pixel, per channel, for EARS'
// relative variance V and relative prefix weight T (the objective the fixed point
// minimises):
//  * Relmse (the default): 1 / sqrt(I~_c^2 + 0.01), the weight of the relative MSE the
//    renderer reports and the benchmarks evaluate (render/image_metrics.h), so that the
//    learning methods minimise the error they are measured by;
//  * Offset: 1 / (I~_c + 0.01), the EARS authors' form. For a pixel of value 0.05 it weighs
//    a squared error 3.5x more than the relative MSE does (both agree for bright pixels),
//    so it spends samples on dark pixels that the reported error hardly rewards.
// Negative estimates (a denoiser may undershoot) count as black in both.
enum class RelativeError { Relmse, Offset };
// "relmse" or "offset"; throws InputError naming both otherwise.
RelativeError parseRelativeError(const std::string& name);
const char* relativeErrorName(RelativeError form);

// Per channel, the relative error's scale of a pixel estimate I~ (see RelativeError), which
// is also the factor of EARS' relative prefix weight. Constant over an iteration, so the
// render loop computes it once per pixel rather than once per sample.
Rgb relativeErrorScale(const Rgb& pixelEstimate, RelativeError form = RelativeError::Relmse);
// Squared relative error of one camera sample: mean_c ((L_c - I~_c) * scale_c)^2, with
// `scale` = relativeErrorScale(I~).
// Inline, as the accumulator below: both run once per camera sample.
inline double squaredRelativeError(const Rgb& value, const Rgb& pixelEstimate, const Rgb& scale) {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
        const double d = (double(value[c]) - double(pixelEstimate[c])) * double(scale[c]);
        e += d * d;
    }
    return e / 3.0;
}
inline double squaredRelativeError(const Rgb& value, const Rgb& pixelEstimate) {
    return squaredRelativeError(value, pixelEstimate, relativeErrorScale(pixelEstimate));
}

struct IterationEstimate {
    double variance = 0;  // V: mean squared relative error per camera sample
    // Relative standard error of V from its samples (0 with fewer than two): how much of
    // a change between iterations' V is noise.
    double varianceRelativeError = 0;
    double cost = 0;  // C: mean cost per camera sample, its fixed part included
    // The fixed cost per camera sample in C (render/sample_overhead.h; 0 unless measured).
    double sampleOverhead = 0;
    double imageFactor = 1;  // sqrt(C / V); 1 when undefined (no samples)
    size_t samples = 0;      // camera samples kept after outlier rejection
    size_t rejected = 0;
};

class ImageStatistics {
public:
    // A per-thread (or per-tile) accumulator: no synchronisation while adding samples.
    // Keeps the `keep` samples with the largest squared errors apart from the sums of all
    // others, so the exact K largest of a pass can be dropped after merging without
    // subtracting (and cancelling) huge values.
    class Accumulator {
    public:
        explicit Accumulator(int keep = 10) : keep_(keep < 0 ? 0 : size_t(keep)) {}
        void add(const Rgb& value, const Rgb& pixelEstimate, double cost) {
            add(value, pixelEstimate, relativeErrorScale(pixelEstimate), cost);
        }
        // `scale` = relativeErrorScale(pixelEstimate).
        void add(const Rgb& value, const Rgb& pixelEstimate, const Rgb& scale, double cost) {
            addError(squaredRelativeError(value, pixelEstimate, scale), cost);
        }
        void addError(double squaredError, double cost) {
            // A NaN sample is the largest outlier of all: rejected first, never summed.
            if (std::isnan(squaredError)) squaredError = INFINITY;
            ++count_;
            // The common case inline: the sample is not among the largest kept so far.
            if (largest_.size() == keep_ &&
                (keep_ == 0 || squaredError <= largest_.front().first)) {
                errorSum_ += squaredError;
                errorSqSum_ += squaredError * squaredError;
                costSum_ += cost;
                return;
            }
            push(squaredError, cost);
        }
        void clear();
        size_t count() const { return count_; }

    private:
        friend class ImageStatistics;
        size_t keep_;
        double errorSum_ = 0, errorSqSum_ = 0, costSum_ = 0;
        size_t count_ = 0;
        void push(double squaredError, double cost);

        std::vector<std::pair<double, double>> largest_;  // min-heap of (error, cost)
    };

    // `outlierRejection`: camera samples dropped per pass, on average. A fraction (the
    // paper's 0.001 % of the pixels is 0.16 on a 128 x 128 image) drops one sample in the
    // pass where the fractions add up to one, so small images keep the paper's share of
    // rejected samples instead of none.
    explicit ImageStatistics(double outlierRejection = 10);

    Accumulator makeAccumulator() const { return Accumulator(keep_); }
    // Thread-safe (a mutex; call once per tile, not per sample). Clears `acc`.
    void merge(Accumulator& acc);
    // Ends a 1-spp pass: drops the pass's samples with the largest squared error from both
    // V and C, as many as the outlier rejection has accumulated whole samples (all of them
    // if the pass has fewer).
    void endPass();
    void beginIteration();
    // Finishes the iteration (ending an open pass) and returns its estimates; the image
    // factor is kept for imageFactor() until the next iteration ends. With several
    // processes the sums of all are pooled first (each has dropped its own passes'
    // outliers), so every process gets the same V and C. `sampleOverhead`: a fixed cost per
    // camera sample that the counted costs leave out, added to C (the same on every
    // process).
    IterationEstimate endIteration(const ProcessGroup& group = singleProcess(),
                                   double sampleOverhead = 0);

    double imageFactor() const { return last_.imageFactor; }
    const IterationEstimate& lastIteration() const { return last_; }
    double outlierRejection() const { return outlierRejection_; }

private:
    double outlierRejection_;
    double rejectionCredit_ = 0;  // fractional samples owed to the rejection
    int keep_ = 0;  // largest samples an accumulator keeps apart: the most a pass may drop
    std::mutex mutex_;
    Accumulator pass_;
    double errorSum_ = 0, errorSqSum_ = 0, costSum_ = 0;
    size_t count_ = 0, rejected_ = 0;
    IterationEstimate last_;
};

// The final image as an inverse-variance combination of iterations (paper Sec. 5, the
// authors' merge, with pooled variances): the learning methods weight an iteration by
// spp_i / V of its class, where the classes are the pre-training iterations (classic RR)
// and the learning iterations, and a class's V is the spp-weighted mean of its iterations'
// V (iteration 0's V is measured against the constant first estimate and left out).
// Within a class the merge is then a plain spp-weighted mean, which is unbiased; only the
// two classes' weights depend on measurements, each pooled over many iterations' samples.
// Those weights are still correlated with the class images they weight (the samples that
// make a class bright also make its V large), so they are used only once both pooled V are
// precise, to within kMaxPooledVarianceError in relative standard error. Until then the
// classes are weighted by spp, which is unbiased, except that the pre-training iterations
// are left out once the learning ones hold kLearningSppToDropPretraining times their spp:
// that threshold reads only spp (whether it applies depends on the V's precision, as the
// choice of spp weights itself does). What an imprecise pre-training V usually means is a heavy
// tail (classic RR's weight grows past the roulette depth where the albedo is above its 0.95
// clamp): a few fireflies too rare to measure, which at spp weights would keep their full
// share of the image. Dropping the pre-training's p of the samples costs at most a factor
// 1 / (1 - p) in variance (1.25 at the threshold) if classic RR is as good as the learned
// method per sample, and gains whenever its V is above about 2.2x the learned one.
//
// Weights from the iterations' own or neighbouring V are not unbiased: such a V comes from
// the samples of an image in the same normalised sum (its own, the previous one, or the
// pixel estimate's), and on small images one sample can rule it: with 64 pixels and rare
// bright paths a 1-spp iteration measures V = 0.01 when it saw no bright path and 0.9 when
// it saw one, and the neighbouring-V merge came out 51 % too bright
// (tests/render/volumetric_toy_test.cpp). Other methods weight by spp.
class IterationMerger {
public:
    explicit IterationMerger(bool weightByVariance) : weightByVariance_(weightByVariance) {}

    // `mean` is the iteration's per-pixel mean over its `spp` samples, `variance` its V
    // (measured against that iteration's pixel estimate), `pretraining` its class; all
    // iterations must have the same resolution.
    // `varianceRelativeError`: V's relative standard error (IterationEstimate).
    void add(const Image& mean, double spp, double variance, bool pretraining = false,
             double varianceRelativeError = 0);
    // Whether the classes are weighted by their pooled V yet (false: by spp).
    bool weighsByVariance() const;
    static constexpr double kMaxPooledVarianceError = 0.1;
    // Whether the pre-training iterations are left out (weight 0): while the pooled V are
    // imprecise, once the learning iterations hold this many times their spp.
    bool dropsPretraining() const;
    static constexpr double kLearningSppToDropPretraining = 4;
    // Empty before the first add().
    Image merged() const;
    // The weight currently given to every iteration added so far (iteration 0 first).
    std::vector<double> weights() const;
    int iterations() const { return int(iterations_.size()); }

private:
    struct Class {
        std::vector<double> sum;  // sum of spp_i img_i, per pixel and channel
        double spp = 0;
        double varianceSum = 0, varianceSpp = 0;  // sum of spp_i V_i, sum of spp_i
        double varianceErrorSq = 0;               // sum of (spp_i se(V_i))^2
    };
    // The class's pooled V, or the other class's when it has none yet (so that the two
    // are then weighted by spp), or 0 when neither has one.
    double pooledVariance(int k) const;
    double classWeight(int k) const;

    bool weightByVariance_;
    int width_ = 0, height_ = 0;  // of the first iteration; all must match
    Class classes_[2];            // 0: pre-training, 1: learning
    struct Entry {
        double spp;
        int cls;
    };
    std::vector<Entry> iterations_;
};

}  // namespace ears
