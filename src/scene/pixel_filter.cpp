#include "scene/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ears {

namespace {

constexpr double kPiD = 3.14159265358979323846;
// Sampling table resolution per axis, and quadrature points per bin for its masses.
constexpr int kBins = 256;
constexpr int kPointsPerBin = 16;

double mitchell(double x, double b, double c) {
    x = std::fabs(x);
    const double x2 = x * x, x3 = x2 * x;
    if (x < 1) return ((12 - 9 * b - 6 * c) * x3 + (-18 + 12 * b + 6 * c) * x2 + (6 - 2 * b)) / 6;
    if (x < 2)
        return ((-b - 6 * c) * x3 + (6 * b + 30 * c) * x2 + (-12 * b - 48 * c) * x +
                (8 * b + 24 * c)) /
               6;
    return 0;
}

}  // namespace

const std::vector<std::string>& PixelFilter::knownTypes() {
    static const std::vector<std::string> types = {"box",      "tent",       "gaussian",
                                                   "mitchell", "catmullrom", "lanczos"};
    return types;
}

PixelFilter::PixelFilter(const FilterSettings& s) : type_(s.type), settings_(s) {
    if (type_ == "box") {
        shape_ = Shape::Box;
        radius_ = 0.5f;
    } else if (type_ == "tent") {
        shape_ = Shape::Tent;
        if (!(s.radius > 0 && s.radius <= 16))
            throw std::invalid_argument("tent radius must lie in (0, 16]");
        radius_ = s.radius;
    } else if (type_ == "gaussian") {
        shape_ = Shape::Gaussian;
        if (!(s.stddev > 0 && s.stddev <= 4))
            throw std::invalid_argument("gaussian stddev must lie in (0, 4]");
        radius_ = 4 * s.stddev;
    } else if (type_ == "mitchell" || type_ == "catmullrom") {
        shape_ = Shape::Mitchell;
        if (type_ == "catmullrom") settings_.b = 0, settings_.c = 0.5f;
        if (!std::isfinite(settings_.b) || !std::isfinite(settings_.c))
            throw std::invalid_argument("mitchell B and C must be finite");
        radius_ = 2;
    } else if (type_ == "lanczos") {
        shape_ = Shape::Lanczos;
        if (s.lobes < 1 || s.lobes > 16)
            throw std::invalid_argument("lanczos lobes must lie in [1, 16]");
        radius_ = float(s.lobes);
    } else {
        throw std::invalid_argument("unknown reconstruction filter '" + type_ + "'");
    }
    if (shape_ == Shape::Gaussian) {
        gaussianAlpha_ = -1.0 / (2.0 * double(s.stddev) * s.stddev);
        gaussianBias_ = std::exp(gaussianAlpha_ * double(radius_) * radius_);
    }
    if (shape_ == Shape::Box) return;
    // Table of |f| per bin (midpoint quadrature) and the integral of f itself. Inside the
    // support no bin may have zero mass, or the offsets where f != 0 in it would never be
    // drawn: a floor of 1e-4 of the largest bin keeps the estimator unbiased.
    binMass_.assign(kBins, 0.0);
    integral_ = 0;
    const double width = 2.0 * radius_ / kBins;
    for (int i = 0; i < kBins; ++i) {
        double absSum = 0;
        for (int k = 0; k < kPointsPerBin; ++k) {
            const double x = -radius_ + width * (i + (k + 0.5) / kPointsPerBin);
            const double f = eval(x);
            absSum += std::fabs(f);
            integral_ += f;
        }
        binMass_[i] = absSum;
    }
    integral_ *= width / kPointsPerBin;
    if (!(integral_ > 0)) throw std::invalid_argument("reconstruction filter integrates to <= 0");
    const double largest = *std::max_element(binMass_.begin(), binMass_.end());
    double total = 0;
    for (double& m : binMass_) total += (m = std::max(m, 1e-4 * largest));
    cdf_.assign(kBins + 1, 0.0);
    for (int i = 0; i < kBins; ++i) {
        binMass_[i] /= total;
        cdf_[i + 1] = cdf_[i] + binMass_[i];
    }
    cdf_.back() = 1.0;
    guide_.assign(kBins + 1, 0);
    int bin = 0;
    for (int j = 0; j <= kBins; ++j) {
        const double u = double(j) / kBins;
        while (bin < kBins - 1 && cdf_[size_t(bin) + 1] <= u) ++bin;
        guide_[size_t(j)] = bin;
    }
}

double PixelFilter::eval(double x) const {
    const double ax = std::fabs(x);
    if (ax > radius_) return 0;
    switch (shape_) {
        case Shape::Box:
            return 1;
        case Shape::Tent:
            return 1 - ax / radius_;
        case Shape::Gaussian:
            return std::max(0.0, std::exp(gaussianAlpha_ * x * x) - gaussianBias_);
        case Shape::Mitchell:
            return mitchell(x, settings_.b, settings_.c);
        case Shape::Lanczos:
            break;
    }
    if (ax < 1e-7) return 1;
    const double x1 = kPiD * ax, x2 = x1 / radius_;
    return std::sin(x1) * std::sin(x2) / (x1 * x2);
}

double PixelFilter::axisPdf(double x) const {
    if (std::fabs(x) > radius_) return 0;
    if (shape_ == Shape::Box) return 1;
    const double width = 2.0 * radius_ / kBins;
    const int i = std::clamp(int((x + radius_) / width), 0, kBins - 1);
    return binMass_[size_t(i)] / width;
}

void PixelFilter::sampleAxis(float u, float& x, float& weight) const {
    // The bin i with cdf_[i] <= u < cdf_[i + 1]: guide_ gives the bin of the table point
    // at or below u, and at most a few bins separate it from u's own.
    const double ud = double(u);
    size_t i = size_t(guide_[std::min(size_t(ud * kBins), size_t(kBins))]);
    while (i + 1 < size_t(kBins) && cdf_[i + 1] <= ud) ++i;
    const double within = binMass_[i] > 0 ? (double(u) - cdf_[i]) / binMass_[i] : 0.5;
    const double width = 2.0 * radius_ / kBins;
    const double xd = -radius_ + width * (double(i) + std::clamp(within, 0.0, 1.0));
    x = float(xd);
    weight = float(eval(xd) / (binMass_[i] / width * integral_));
}

FilterSample PixelFilter::sample(Vec2 u) const {
    FilterSample s;
    if (shape_ == Shape::Box) {
        s.offset = Vec2(u.x - 0.5f, u.y - 0.5f);
        return s;
    }
    float wx = 1, wy = 1;
    sampleAxis(u.x, s.offset.x, wx);
    sampleAxis(u.y, s.offset.y, wy);
    s.weight = wx * wy;
    return s;
}

}  // namespace ears
