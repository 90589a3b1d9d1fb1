#include "core/distribution.h"

#include <algorithm>
#include <cmath>

namespace ears {

Distribution1D::Distribution1D(std::vector<float> weights) {
    const size_t n = weights.size();
    cdf_.assign(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const double w = std::isfinite(weights[i]) && weights[i] > 0 ? weights[i] : 0.0;
        cdf_[i + 1] = cdf_[i] + w;
    }
    total_ = cdf_[n];
    pmf_.assign(n, 0.0f);
    if (total_ > 0) {
        for (size_t i = 0; i < n; ++i)
            pmf_[i] = static_cast<float>((cdf_[i + 1] - cdf_[i]) / total_);
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= total_;
        cdf_[n] = 1.0;
    }
}

size_t Distribution1D::sampleReuse(float& u) const {
    // First index whose cdf exceeds u; zero-probability cells are never returned.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u));
    size_t i = static_cast<size_t>(std::max<ptrdiff_t>(0, (it - cdf_.begin()) - 1));
    i = std::min(i, pmf_.size() - 1);
    while (i > 0 && pmf_[i] == 0) --i;  // guards against u landing exactly on a flat cdf step
    while (i + 1 < pmf_.size() && pmf_[i] == 0) ++i;
    const double width = cdf_[i + 1] - cdf_[i];
    const double rescaled = width > 0 ? (u - cdf_[i]) / width : 0.0;
    u = static_cast<float>(std::clamp(rescaled, 0.0, static_cast<double>(kOneMinusEpsilon)));
    return i;
}

float Distribution1D::sampleContinuous(float u, float* pdf, size_t* index) const {
    float rest = u;
    const size_t i = sampleReuse(rest);
    if (pdf) *pdf = pmf_[i] * static_cast<float>(pmf_.size());
    if (index) *index = i;
    return std::min((static_cast<float>(i) + rest) / static_cast<float>(pmf_.size()),
                    kOneMinusEpsilon);
}

Distribution2D::Distribution2D(const std::vector<float>& weights, size_t width, size_t height)
    : width_(width), height_(height) {
    std::vector<float> rowSums(height, 0.0f);
    conditional_.reserve(height);
    for (size_t y = 0; y < height; ++y) {
        std::vector<float> row(weights.begin() + static_cast<ptrdiff_t>(y * width),
                               weights.begin() + static_cast<ptrdiff_t>((y + 1) * width));
        conditional_.emplace_back(row);
        rowSums[y] = static_cast<float>(conditional_.back().total());
    }
    marginal_ = Distribution1D(rowSums);
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf) const {
    float pdfV = 0, pdfU = 0;
    size_t row = 0;
    const float v = marginal_.sampleContinuous(u.y, &pdfV, &row);
    const float x = conditional_[row].sampleContinuous(u.x, &pdfU, nullptr);
    if (pdf) *pdf = pdfU * pdfV;
    return {x, v};
}

float Distribution2D::pdf(Vec2 uv) const {
    const size_t col = std::min(static_cast<size_t>(uv.x * static_cast<float>(width_)), width_ - 1);
    const size_t row =
        std::min(static_cast<size_t>(uv.y * static_cast<float>(height_)), height_ - 1);
    return marginal_.pmf(row) * static_cast<float>(height_) * conditional_[row].pmf(col) *
           static_cast<float>(width_);
}

}  // namespace ears
