// A method per vertex kind (rrs/per_kind_policy.h): names, dispatch by kind, one shared
// cache for two learning methods, one image factor.
#include <gtest/gtest.h>

#include "core/error.h"
#include "rrs/ears_policy.h"
#include "rrs/per_kind_policy.h"
#include "rrs/policy_factory.h"

namespace ears {
namespace {

RrsParams params() {
    RrsParams p;
    p.sceneBounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    p.pretrainIterations = 1;
    p.rrDepth = 1;
    return p;
}

TEST(PerKindPolicy, NamesArePairsOfCanonicalNames) {
    EXPECT_EQ(canonicalRrsName("classic/EARS"), "classic/ears-rrs");
    EXPECT_EQ(canonicalRrsName("ADRRS/adrrs"), "adrrs");
    EXPECT_EQ(canonicalRrsName("ears-rrs"), "ears-rrs");
    EXPECT_EQ(perKindRrsName("none", "classic"), "none/classic");
    EXPECT_THROW(canonicalRrsName("classic/bogus"), InputError);
    EXPECT_THROW(canonicalRrsName("a/b/c"), InputError);
    EXPECT_EQ(createRrsPolicy("classic/ears-rrs", params())->name(), "classic/ears-rrs");
    // The same method on both kinds is that method, not a pair.
    EXPECT_EQ(dynamic_cast<PerKindPolicy*>(createRrsPolicy("adrrs/ADRRS", params()).get()),
              nullptr);
}

TEST(PerKindPolicy, DispatchesByVertexKind) {
    auto policy = createRrsPolicy("none/classic", params());
    VertexContext ctx;
    ctx.depth = 3;
    ctx.throughput = Rgb(0.1f);
    ctx.albedo = Rgb(0.5f);
    ctx.kind = VertexKind::Surface;
    EXPECT_EQ(policy->factor(ctx), 1.0f);  // none
    ctx.kind = VertexKind::Medium;
    EXPECT_FLOAT_EQ(policy->factor(ctx), 0.05f);  // classic: throughput x albedo
    EXPECT_FALSE(policy->learns());
    // The surface method reads no albedo, so surface vertices need not evaluate one.
    EXPECT_FALSE(policy->usesAlbedo());
    EXPECT_TRUE(createRrsPolicy("classic/none", params())->usesAlbedo());
}

TEST(PerKindPolicy, TwoLearningMethodsShareOneCacheAndOneImageFactor) {
    auto policy = createRrsPolicy("adrrs/ears-rrs", params());
    auto* pair = dynamic_cast<PerKindPolicy*>(policy.get());
    ASSERT_NE(pair, nullptr);
    EXPECT_TRUE(policy->learns());
    const auto* surface = dynamic_cast<const CachedLearningPolicy*>(&pair->surface());
    const auto* medium = dynamic_cast<const EarsPolicy*>(&pair->medium());
    ASSERT_NE(surface, nullptr);
    ASSERT_NE(medium, nullptr);
    EXPECT_EQ(surface->sharedCache(), medium->sharedCache());
    EXPECT_EQ(policy->statisticsCache(), &medium->cache());
    // The EARS medium method needs the decision table and its splitting variance.
    EXPECT_TRUE(medium->cache().params().earsDecisions);
    EXPECT_TRUE(medium->cache().params().withinVertexVariance);

    // Splats of each kind land in that kind's tree; one rebuild serves both.
    policy->beginIteration(0);
    for (VertexKind kind : {VertexKind::Surface, VertexKind::Medium})
        for (int i = 0; i < 100; ++i) {
            VertexContext ctx;
            ctx.kind = kind;
            ctx.position = Vec3(0.5f);
            ctx.direction = Vec3(0, 0, 1);
            ctx.directionResolution = kind == VertexKind::Medium ? 1 : 4;
            policy->record(ctx, Rgb(kind == VertexKind::Medium ? 2.0f : 1.0f), Rgb(4), 3, 1);
        }
    policy->endIteration(0.7);
    const StatisticsCache& cache = medium->cache();
    EXPECT_EQ(cache.totals(VertexKind::Surface, Vec3(0.5f), Vec3(0, 0, 1), 3).count, 100);
    EXPECT_EQ(cache.totals(VertexKind::Medium, Vec3(0.5f), Vec3(0, 0, 1), 3, 1).count, 100);
    EXPECT_DOUBLE_EQ(cache.totals(VertexKind::Medium, Vec3(0.5f), Vec3(0, 0, 1), 3, 1).sum[0], 200);
    EXPECT_DOUBLE_EQ(medium->imageFactor(), 0.7);
    policy->beginIteration(1);
    EXPECT_FALSE(policy->pretraining());
}

TEST(PerKindPolicy, ALearningMethodBesideAFixedOneKeepsItsOwnCache) {
    auto policy = createRrsPolicy("classic/ears-rr", params());
    ASSERT_TRUE(policy->learns());
    ASSERT_NE(policy->statisticsCache(), nullptr);
    EXPECT_TRUE(policy->needsPixelEstimate());
    // Classic at surfaces: a surface vertex's record() must not reach the EARS cache.
    VertexContext ctx;
    ctx.kind = VertexKind::Surface;
    ctx.position = Vec3(0.5f);
    ctx.direction = Vec3(0, 0, 1);
    policy->record(ctx, Rgb(1), Rgb(1), 1, 1);
    policy->endIteration(1.0);
    EXPECT_EQ(
        policy->statisticsCache()->totals(VertexKind::Surface, Vec3(0.5f), Vec3(0, 0, 1), 3).count,
        0);
}

}  // namespace
}  // namespace ears
