// A method per vertex kind: one RRS policy decides at surface vertices, another at medium
// vertices (--rrs-surface / --rrs-medium, or a method name "surface/medium"). Both run in
// one learning loop with one image factor sqrt(C / V) (C and V are properties of the
// whole image), and two learning methods share one statistics cache, whose surface and
// medium trees never mix. Each vertex costs one virtual call more than a single method
// (the pair dispatches on the kind to a policy it holds by pointer).
#pragma once

#include <memory>
#include <string>

#include "rrs/policy.h"

namespace ears {

class PerKindPolicy final : public RrsPolicy {
public:
    PerKindPolicy(std::unique_ptr<RrsPolicy> surface, std::unique_ptr<RrsPolicy> medium);

    // "surface/medium", each the canonical name of its method.
    std::string name() const override { return surface_->name() + "/" + medium_->name(); }
    float factor(const VertexContext& ctx) const override { return of(ctx.kind).factor(ctx); }
    bool learns() const override { return learns_; }
    bool needsPixelEstimate() const override {
        return surface_->needsPixelEstimate() || medium_->needsPixelEstimate();
    }
    float shadowRouletteEdge(VertexKind kind) const override {
        return of(kind).shadowRouletteEdge(kind);
    }
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override {
        RrsPolicy& p = of(ctx.kind);
        if (p.learns()) p.record(ctx, lrSum, lrSumSq, cost, n);
    }
    int64_t prepareVertex(VertexKind kind, const Vec3& position, const Vec3& direction,
                          int directionResolution) const override {
        return of(kind).prepareVertex(kind, position, direction, directionResolution);
    }
    void beginIteration(int iteration) override;
    void endIteration(double imageFactor) override;
    bool pretraining() const override { return surface_->pretraining() || medium_->pretraining(); }
    const StatisticsCache* statisticsCache() const override;
    void shareStatistics(const ProcessGroup* group) override {
        surface_->shareStatistics(group);
        medium_->shareStatistics(group);
    }

    const RrsPolicy& surface() const { return *surface_; }
    const RrsPolicy& medium() const { return *medium_; }

private:
    RrsPolicy& of(VertexKind kind) const {
        return kind == VertexKind::Surface ? *surface_ : *medium_;
    }
    void updateFlags();

    std::unique_ptr<RrsPolicy> surface_, medium_;
    bool learns_ = false;
};

}  // namespace ears
