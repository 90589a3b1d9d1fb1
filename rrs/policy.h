// Russian roulette and splitting (RRS) policies. The integrator asks `factor` at every
// scattering vertex and continues the path floor(q + xi) times, dividing each
// continuation's contribution by q. Learning policies also receive, per vertex, the sum
// and sum of squares of the continuations' reflected-radiance estimates and the cost of
// the vertex's subtree (`record`), and rebuild their decision data between iterations.
#pragma once

#include <memory>
#include <string>

#include "core/rgb.h"
#include "rrs/vertex_context.h"

namespace ears {

class RrsPolicy {
public:
    virtual ~RrsPolicy() = default;

    virtual std::string name() const = 0;

    // The real-valued RRS factor q >= 0 at this vertex (1 = plain continuation).
    virtual float factor(const VertexContext& ctx) const = 0;

    // True if record() stores anything: the integrator skips computing second moments
    // and costs per vertex when it is false.
    virtual bool learns() const { return false; }
    // True if the policy reads VertexContext::relativeWeight (needs a pixel estimate).
    virtual bool needsPixelEstimate() const { return false; }

    // One splat per vertex: `lrSum`/`lrSumSq` are the sums over the n continuations of the
    // vertex's reflected-radiance estimate and its square (per channel, before dividing
    // by q); `cost` is the cost of the vertex's whole subtree.
    virtual void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq,
                        double cost, int n) {
        (void)ctx, (void)lrSum, (void)lrSumSq, (void)cost, (void)n;
    }
};

// No roulette, no splitting: q = 1 everywhere.
class NoRrsPolicy final : public RrsPolicy {
public:
    std::string name() const override { return "none"; }
    float factor(const VertexContext&) const override { return 1.0f; }
};

// Throughput x albedo roulette from a start depth, survival capped at maxSurvival.
class ClassicRrPolicy final : public RrsPolicy {
public:
    explicit ClassicRrPolicy(int startDepth = 5, float maxSurvival = 0.95f)
        : startDepth_(startDepth), maxSurvival_(maxSurvival) {}
    std::string name() const override { return "classic"; }
    float factor(const VertexContext& ctx) const override;

private:
    int startDepth_;
    float maxSurvival_;
};

}  // namespace ears
