#include "scene/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ears {

namespace {

constexpr double kPiD = 3.14159265358979323846;
// Resolution of the |f| table per axis, and quadrature points per bin for its masses.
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
    std::vector<double> binMass(kBins, 0.0);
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
        binMass[size_t(i)] = absSum;
    }
    integral_ *= width / kPointsPerBin;
    if (!(integral_ > 0)) throw std::invalid_argument("reconstruction filter integrates to <= 0");
    const double largest = *std::max_element(binMass.begin(), binMass.end());
    double total = 0;
    for (double& m : binMass) total += (m = std::max(m, 1e-4 * largest));
    // The cells: the table's inverse cdf at u = j / kCells, so that each cell holds 1 /
    // kCells of the probability. The floor makes the cdf strictly increasing, so no cell
    // is empty and together they tile the support.
    std::vector<double> starts(kCells + 1);
    starts.front() = -radius_;
    starts.back() = radius_;
    double below = 0;  // the table's cdf at the start of bin i
    int i = 0;
    for (int j = 1; j < kCells; ++j) {
        const double u = double(j) / kCells * total;
        while (i < kBins - 1 && below + binMass[size_t(i)] <= u) below += binMass[size_t(i++)];
        const double within = std::clamp((u - below) / binMass[size_t(i)], 0.0, 1.0);
        starts[size_t(j)] = -radius_ + width * (i + within);
    }
    cells_.resize(kCells);
    for (int j = 0; j < kCells; ++j) {
        Cell& c = cells_[size_t(j)];
        c.start = float(starts[size_t(j)]);
        c.width = float(starts[size_t(j) + 1] - starts[size_t(j)]);
        // weight = f(x) / (pdf(x) integral), with pdf(x) = 1 / (kCells width) in the cell:
        // the width sampleAxis draws over (and axisPdf reports), rounded to float.
        c.weightScale = float(kCells * double(c.width) / integral_);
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
    // The last cell starting at or below x.
    const auto after = std::upper_bound(cells_.begin(), cells_.end(), x,
                                        [](double v, const Cell& c) { return v < c.start; });
    const Cell& c = after == cells_.begin() ? cells_.front() : *(after - 1);
    return 1.0 / (double(kCells) * c.width);
}

void PixelFilter::sampleAxis(float u, float& x, float& weight) const {
    // u picks a cell of equal probability and its place within it: no search, one eval.
    const float scaled = u * float(kCells);
    const int j = std::min(int(scaled), kCells - 1);
    const Cell& c = cells_[size_t(j)];
    const float within = std::clamp(scaled - float(j), 0.0f, 1.0f);
    x = std::clamp(c.start + within * c.width, -radius_, radius_);
    weight = float(eval(double(x))) * c.weightScale;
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
