#include "render/prefix_variance.h"

#include <algorithm>
#include <cmath>

namespace ears {

double continuationSampleVariance(const Rgb& sum, const Rgb& sumSq, int n, const Rgb& weight) {
    if (n < 2) return 0;
    double w = 0;
    for (int c = 0; c < 3; ++c) {
        const double t = double(weight[c]);
        const double mean = double(sum[c]) / n;
        // Clamped: rounding can leave a tiny negative for n equal contributions. Written so
        // that a NaN stays NaN, for the caller to see.
        const double raw = (double(sumSq[c]) - n * mean * mean) / (n - 1);
        const double variance = raw < 0 ? 0.0 : raw;
        w += t * t * variance;
    }
    return w / 3.0;
}

PrefixVarianceEstimate estimatePrefixVariance(std::vector<PixelSplitVariance> pixels, int n,
                                              double discardFraction) {
    PrefixVarianceEstimate e;
    std::sort(pixels.begin(), pixels.end(),
              [](const PixelSplitVariance& a, const PixelSplitVariance& b) {
                  return a.variance < b.variance;
              });
    const size_t discard = size_t(std::floor(double(pixels.size()) * discardFraction));
    e.pixels = pixels.size() - std::min(discard, pixels.size());
    if (e.pixels == 0) return e;
    double v1Sum = 0, v1SquareSum = 0, varianceSum = 0, withinSum = 0;
    for (size_t i = 0; i < e.pixels; ++i) {
        const double v1 = pixels[i].variance - pixels[i].within / n;
        v1Sum += v1;
        v1SquareSum += v1 * v1;
        varianceSum += pixels[i].variance;
        withinSum += pixels[i].within;
    }
    const double count = double(e.pixels);
    e.v1 = v1Sum / count;
    e.splitVariance = varianceSum / count;
    e.continuationVariance = withinSum / count;
    // Pixels are independent: the standard error of their mean.
    if (e.pixels > 1)
        e.v1StandardError =
            std::sqrt(std::max(0.0, (v1SquareSum - count * e.v1 * e.v1) / (count - 1)) / count);
    return e;
}

}  // namespace ears
