// Per-pixel accumulation of camera samples: running sums in double precision, so that
// long renders do not lose precision and per-pixel variances come for free.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/process_group.h"
#include "core/rgb.h"
#include "core/vec.h"
#include "render/integrator.h"

namespace ears {

class Film {
public:
    // `variance`: keep the sums of squares behind sampleVariance(). The learning render
    // loop's per-iteration films do not (their variance is never written), which halves
    // what every camera sample writes.
    Film(int width, int height, bool auxiliary, bool variance = true);

    int width() const { return width_; }
    int height() const { return height_; }
    bool hasAuxiliary() const { return auxiliary_; }

    void addSample(int x, int y, const Rgb& L);
    void addAuxiliary(int x, int y, const Rgb& albedo, const Vec3& normal);
    // Per-pixel mean RRS factor at depths 1..3 per vertex kind (the paper's Fig. 1 maps);
    // off by default.
    void enableFactorMaps();
    bool hasFactorMaps() const { return !factorSum_.empty(); }
    void addFactors(int x, int y, const DepthFactorSums& f);
    // Mean factor of the `kind` vertices at `depth` (1..3) per pixel; 1 where the pixel saw
    // no such vertex.
    Image factorMap(VertexKind kind, int depth) const;

    uint64_t sampleCount(int x, int y) const { return count_[index(x, y)]; }
    Image mean() const;
    // Unbiased per-pixel sample variance of one sample (divide by spp for the mean's);
    // zero everywhere for a film made without `variance`.
    Image sampleVariance() const;
    Image albedo() const;
    Image normal() const;

    // Replaces every process's sums and counts by their totals over `group`, so that each
    // holds the film of all of them (MPI renders; identity for a single process). Every
    // process's film must have the same size and layers.
    void sumOver(const ProcessGroup& group);

private:
    size_t index(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }
    int width_, height_;
    bool auxiliary_;
    std::vector<double> sum_, sumSq_;  // 3 per pixel (sumSq_ empty without variance)
    std::vector<uint64_t> count_;
    std::vector<float> albedo_, normal_;          // 3 per pixel, summed
    std::vector<float> factorSum_, factorCount_;  // kKinds x kDepths per pixel
};

}  // namespace ears
