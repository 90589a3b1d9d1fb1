// Reconstruction filters by filter importance sampling (Ernst et al. 2006; pbrt-v4's
// FilterSampler): each camera sample of pixel (x, y) is placed at the pixel centre plus
// an offset drawn from the filter and counts for that pixel only, with weight
// f(offset) / (pdf(offset) * integral of f). The pixel value, the mean of weight * L, is
// then an unbiased estimate of the filtered image, and every pixel's samples stay
// independent, so per-pixel variance and EARS' per-pixel statistics remain valid.
//
// Filters are separable, f(x, y) = f(x) f(y), with Mitsuba 3's definitions: box (radius
// 0.5), tent (radius 1), gaussian (stddev 0.5, cut at 4 stddev, minus its value there),
// mitchell (B = C = 1/3, radius 2), catmullrom (B = 0, C = 1/2) and lanczos (3 lobes).
// Each axis is sampled from a table of |f| (negative lobes by a negative weight); box is
// sampled exactly with weight 1, as before filters existed.
#pragma once

#include <string>
#include <vector>

#include "core/vec.h"

namespace ears {

struct FilterSettings {
    std::string type = "box";  // box | tent | gaussian | mitchell | catmullrom | lanczos
    float radius = 0.5f;       // tent; derived from the others' parameters
    float stddev = 0.5f;       // gaussian
    float b = 1.0f / 3.0f, c = 1.0f / 3.0f;  // mitchell
    int lobes = 3;                           // lanczos
};

struct FilterSample {
    Vec2 offset;          // from the pixel centre, in pixels
    float weight = 1.0f;  // f / (pdf * integral of f); negative in negative lobes
};

// Where a camera sample of a pixel lands on the film, and the weight of its radiance.
struct PixelSample {
    Vec2 filmPosition;
    float weight = 1.0f;
};

class PixelFilter {
public:
    // Throws std::invalid_argument on an unknown type or parameters out of range.
    explicit PixelFilter(const FilterSettings& settings = {});

    const std::string& type() const { return type_; }
    float radius() const { return radius_; }
    bool isBox() const { return shape_ == Shape::Box; }
    // The 1D filter f(x) (not normalised).
    double eval(double x) const;
    // Draws an offset from two uniform numbers in [0, 1).
    FilterSample sample(Vec2 u) const;
    // A camera sample of pixel (x, y) from two uniform numbers: uniform over the pixel with
    // weight 1 for the box filter, else the pixel centre plus an offset from sample().
    PixelSample samplePixel(int x, int y, Vec2 u) const {
        if (isBox()) return {Vec2(float(x) + u.x, float(y) + u.y), 1.0f};
        const FilterSample fs = sample(u);
        return {Vec2(float(x) + 0.5f + fs.offset.x, float(y) + 0.5f + fs.offset.y), fs.weight};
    }
    // Density of one axis' offset (what sample() draws from), for tests.
    double axisPdf(double x) const;

    static const std::vector<std::string>& knownTypes();

private:
    // One axis: the offset and its weight.
    void sampleAxis(float u, float& x, float& weight) const;

    // The type resolved once: eval() runs twice per camera sample.
    enum class Shape { Box, Tent, Gaussian, Mitchell, Lanczos };
    std::string type_;
    Shape shape_ = Shape::Box;
    FilterSettings settings_;
    float radius_ = 0.5f;
    double gaussianAlpha_ = 0, gaussianBias_ = 0;  // exp(alpha x^2) - bias
    double integral_ = 1;                          // of f over [-radius, radius]
    // The sampling density: kCells cells of equal probability that tile the support, each
    // sampled uniformly (the inverse cdf of a table of |f|, see the constructor), so that
    // drawing an offset is one lookup (sampleAxis runs twice per camera sample).
    static constexpr int kCells = 1024;
    struct Cell {
        float start, width;
        float weightScale;  // 1 / (pdf in the cell * integral of f)
    };
    std::vector<Cell> cells_;
};

}  // namespace ears
