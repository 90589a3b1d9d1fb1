// Discrete and piecewise-constant distributions built from tabulated weights.
#pragma once

#include <cstddef>
#include <vector>

#include "core/vec.h"

namespace ears {

// Discrete distribution over n items with probabilities proportional to the weights.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(std::vector<float> weights);

    size_t size() const { return pmf_.size(); }
    bool empty() const { return pmf_.empty() || total_ <= 0; }
    double total() const { return total_; }
    float pmf(size_t i) const { return pmf_[i]; }

    // Picks an index; `u` is rescaled to a fresh uniform number in [0, 1).
    size_t sampleReuse(float& u) const;
    size_t sample(float u) const {
        float v = u;
        return sampleReuse(v);
    }
    // Continuous sampling over [0, 1): the cell is chosen discretely, the offset linearly.
    float sampleContinuous(float u, float* pdf, size_t* index) const;

private:
    std::vector<float> pmf_;
    std::vector<double> cdf_;  // size n + 1, cdf_[n] == 1
    double total_ = 0;
};

// Piecewise-constant 2D density on [0,1)^2 (rows = v, columns = u).
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& weights, size_t width, size_t height);

    // Returns (u, v) in [0,1)^2 and the density with respect to the unit square.
    Vec2 sample(Vec2 u, float* pdf) const;
    float pdf(Vec2 uv) const;

private:
    std::vector<Distribution1D> conditional_;
    Distribution1D marginal_;
    size_t width_ = 0, height_ = 0;
};

}  // namespace ears
