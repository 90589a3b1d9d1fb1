// The cache's direction for surface vertices (render/surface_bin_direction.h): diffuse
// reflectors are binned by the normal of the side they are reached from, everything else by
// the arriving direction. The premise is checked too: a purely diffuse BSDF evaluates,
// weighs and samples the same for every outgoing direction on one side.
#include <gtest/gtest.h>

#include <memory>

#include "core/rng.h"
#include "core/warp.h"
#include "render/surface_bin_direction.h"
#include "rrs/direction_bins.h"
#include "rrs/statistics_cache.h"
#include "scene/bsdfs/blend.h"
#include "scene/bsdfs/diffuse.h"
#include "scene/bsdfs/plastic.h"
#include "scene/bsdfs/two_sided.h"
#include "scene/texture.h"

namespace ears {
namespace {

TextureRef constant(float v) { return std::make_shared<ConstantTexture>(Rgb(v)); }

Vec3 randomDirection(Pcg32& rng) { return squareToUniformSphere(rng.next2D()); }

TEST(SurfaceBinDirection, DiffuseVerticesAreBinnedByTheSideTheyAreReachedFrom) {
    const auto diffuse = std::make_shared<DiffuseBsdf>(constant(0.6f));
    const BlendBsdf blend(constant(0.3f), diffuse, std::make_shared<DiffuseBsdf>(constant(0.2f)));
    const TwoSidedBsdf twoSided(diffuse);
    Pcg32 rng(3, 11);
    for (const Bsdf* bsdf :
         {static_cast<const Bsdf*>(diffuse.get()), static_cast<const Bsdf*>(&blend),
          static_cast<const Bsdf*>(&twoSided)}) {
        for (int i = 0; i < 200; ++i) {
            const Vec3 ng = randomDirection(rng);
            const Vec3 arriving = randomDirection(rng);
            if (std::abs(dot(arriving, ng)) < 1e-3f) continue;
            const Vec3 binned = surfaceBinDirection(*bsdf, arriving, ng);
            // The normal of the side the ray comes from: it faces the arriving ray.
            EXPECT_LT(dot(binned, arriving), 0.0f);
            EXPECT_NEAR(std::abs(dot(binned, ng)), 1.0f, 1e-6f);
            // Every arrival on that side lands in one bin; the other side in another.
            const Vec3 sameSide = dot(arriving, ng) < 0 ? -ng : ng;
            const Vec3 other = surfaceBinDirection(*bsdf, -arriving, ng);
            for (int r : {1, 2, kSurfaceDirectionResolution}) {
                EXPECT_EQ(
                    StatisticsCache::directionBin(binned, r),
                    StatisticsCache::directionBin(surfaceBinDirection(*bsdf, sameSide, ng), r));
                EXPECT_EQ(StatisticsCache::directionBin(other, r),
                          StatisticsCache::directionBin(-binned, r));
            }
        }
    }
}

TEST(SurfaceBinDirection, OtherBsdfsAreBinnedByTheArrivingDirection) {
    const auto plastic =
        std::make_shared<PlasticBsdf>(1.49f, constant(0.5f), constant(1.0f), false);
    const BlendBsdf mixed(constant(0.5f), std::make_shared<DiffuseBsdf>(constant(0.5f)), plastic);
    Pcg32 rng(4, 12);
    for (const Bsdf* bsdf :
         {static_cast<const Bsdf*>(plastic.get()), static_cast<const Bsdf*>(&mixed)}) {
        for (int i = 0; i < 50; ++i) {
            const Vec3 ng = randomDirection(rng), arriving = randomDirection(rng);
            const Vec3 binned = surfaceBinDirection(*bsdf, arriving, ng);
            EXPECT_EQ(binned.x, arriving.x);
            EXPECT_EQ(binned.y, arriving.y);
            EXPECT_EQ(binned.z, arriving.z);
        }
    }
}

// Why the arriving direction carries nothing at a diffuse vertex: for any two outgoing
// directions in the upper hemisphere, eval and pdf agree for every incident direction, and
// sampling with the same random numbers gives the same direction and weight. So the
// continuation's distribution, and every statistic cached from it, is the same.
TEST(SurfaceBinDirection, ADiffuseBsdfDoesNotDependOnTheOutgoingDirection) {
    const DiffuseBsdf diffuse(constant(0.7f));
    Pcg32 rng(5, 13);
    for (int i = 0; i < 200; ++i) {
        const Vec3 woA = squareToCosineHemisphere(rng.next2D());
        const Vec3 woB = squareToCosineHemisphere(rng.next2D());
        const Vec3 wi = squareToUniformSphere(rng.next2D());
        const Rgb fA = diffuse.eval({}, woA, wi), fB = diffuse.eval({}, woB, wi);
        EXPECT_EQ(fA.r, fB.r);
        EXPECT_EQ(diffuse.pdf({}, woA, wi), diffuse.pdf({}, woB, wi));
        const float uLobe = rng.nextFloat();
        const Vec2 u = rng.next2D();
        const auto a = diffuse.sample({}, woA, uLobe, u), b = diffuse.sample({}, woB, uLobe, u);
        ASSERT_EQ(bool(a), bool(b));
        if (!a) continue;
        EXPECT_EQ(a->wi.x, b->wi.x);
        EXPECT_EQ(a->wi.z, b->wi.z);
        EXPECT_EQ(a->weight.g, b->weight.g);
    }
}

}  // namespace
}  // namespace ears
