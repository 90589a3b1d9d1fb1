// Renders on two MPI ranks (ctest runs this under `mpirun -np 2 --oversubscribe`): the
// collectives, the exact pooling of films and EARS statistics, caches that stay identical
// on every rank, and images that agree with one process rendering alone.
//
// Every test is collective: both ranks run it. Checks use EXPECT (never ASSERT) around
// collectives, so that a failing rank still takes part in every later collective.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "mpi/mpi_process_group.h"
#include "render/film.h"
#include "render/render_session.h"
#include "render/render_test_util.h"
#include "rrs/statistics_cache.h"
#include "scene/loader.h"
#include "scene/scene.h"
#include "support/statistics.h"

namespace ears {
namespace {
using namespace ears::test;

const MpiProcessGroup* gGroup = nullptr;
const ProcessGroup& world() { return *gGroup; }

std::unique_ptr<Scene> loadProjectScene(const std::string& name, int size) {
    LoadOptions load;
    load.filmWidth = load.filmHeight = size;
    return loadScene(std::string(EARS_SOURCE_DIR) + "/scenes/" + name, load);
}

TEST(Mpi, RunsOnTwoRanks) { EXPECT_EQ(world().size(), 2); }

TEST(Mpi, CollectivesCombineEveryRank) {
    const double r = world().rank();
    std::vector<double> sum = {1.0, r, 0.25 * r};
    world().sum(sum);
    EXPECT_EQ(sum, (std::vector<double>{2.0, 1.0, 0.25}));
    std::vector<double> most = {r, -r};
    world().maximum(most);
    EXPECT_EQ(most, (std::vector<double>{1.0, 0.0}));
    std::vector<double> fromRoot = {10.0 + r};
    world().broadcast(fromRoot);
    EXPECT_EQ(fromRoot[0], 10.0);
    const double mine[] = {r, 2 * r};
    EXPECT_EQ(world().gather(mine), (std::vector<double>{0, 0, 1, 2}));
    EXPECT_GT(world().communication().calls, 0u);
}

TEST(Mpi, FilmsPoolExactly) {
    Film film(4, 3, /*auxiliary=*/true);
    const float r = float(world().rank());
    film.addSample(1, 2, Rgb(1.0f + r, 2.0f, 0.5f * r));
    film.addSample(3, 0, Rgb(r));
    film.addAuxiliary(1, 2, Rgb(0.25f), Vec3(0, 0, 1));
    film.sumOver(world());
    EXPECT_EQ(film.sampleCount(1, 2), 2u);
    EXPECT_EQ(film.sampleCount(3, 0), 2u);
    EXPECT_EQ(film.mean().at(1, 2), Rgb(1.5f, 2.0f, 0.25f));
    EXPECT_EQ(film.albedo().at(1, 2), Rgb(0.25f));
}

// The splats of rank `rank`: positions and directions over the scene, values that are
// multiples of 1/8 and counts that are powers of two, so that every sum below (and the
// within-vertex sums, sumSq - sum^2 / n) is exact in any order.
struct Splat {
    VertexKind kind;
    Vec3 position, direction;
    Rgb sum, sumSq;
    double cost;
    int n;
};
std::vector<Splat> splatsOf(int rank, int count) {
    Pcg32 rng(1234 + uint64_t(rank), 0);
    std::vector<Splat> out;
    for (int i = 0; i < count; ++i) {
        Splat s;
        s.kind = i % 3 == 0 ? VertexKind::Medium : VertexKind::Surface;
        s.position = Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        s.direction =
            normalize(Vec3(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f));
        s.n = 1 << int(rng.nextFloat() * 3);  // powers of two: sum^2 / n stays exact
        const float v = std::floor(rng.nextFloat() * 16.0f) / 8.0f;
        s.sum = Rgb(v, 2 * v, 0.5f * v);
        s.sumSq = Rgb(v * v, 4 * v * v, 0.25f * v * v);
        s.cost = double(s.n) * (1.0 + std::floor(rng.nextFloat() * 8.0));
        out.push_back(s);
    }
    return out;
}

CacheParams smallCache() {
    CacheParams p;
    p.bounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    p.mediumBounds = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    p.splitThreshold = 40;  // the splats below split leaves, so the tree shapes are compared
    p.usableThreshold = 20;
    p.presplitDepth = 1;
    p.earsDecisions = true;
    p.withinVertexVariance = true;
    return p;
}

// The pooled statistics are exactly what the ranks splatted, summed: a cache on each rank
// fed its own splats and rebuilt across the ranks equals, bit for bit (its content hash),
// one cache fed every rank's splats on one process; and the ranks' caches are equal. The
// ranks have different thread counts (1 and 2) under a memory cap that bites, so that
// their trees stay equal only if they agree on what the cap reserves per thread.
TEST(Mpi, CacheStatisticsPoolExactlyAndStayIdentical) {
    CacheParams params = smallCache();
    // About 70 nodes at one thread, 49 at two: splits stop at different sizes.
    params.memoryCapBytes = StatisticsCache::gridBytes() + StatisticsCache::splatLogBytes(2) +
                            60 * StatisticsCache::nodeBytes(true, true, 1);
    std::unique_ptr<StatisticsCache> shared, alone;
    {
        tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    size_t(1 + world().rank()));
        shared = std::make_unique<StatisticsCache>(params);
    }
    {
        tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
        alone = std::make_unique<StatisticsCache>(params);
    }
    shared->shareWith(&world());
    EXPECT_EQ(shared->threads(), 2);
    for (int iteration = 0; iteration < 3; ++iteration) {
        const int count = 3000 * (iteration + 1);
        for (const Splat& s : splatsOf(world().rank() + 10 * iteration, count))
            shared->splat(s.kind, s.position, s.direction, s.sum, s.sumSq, s.cost, s.n);
        for (int r = 0; r < world().size(); ++r)
            for (const Splat& s : splatsOf(r + 10 * iteration, count))
                alone->splat(s.kind, s.position, s.direction, s.sum, s.sumSq, s.cost, s.n);
        shared->rebuild();
        alone->rebuild();
        EXPECT_GT(shared->nodeCount(), size_t(2 * 9)) << "the splats split no leaf";
        EXPECT_EQ(shared->nodeCount(), alone->nodeCount()) << "iteration " << iteration;
        EXPECT_EQ(shared->contentHash(), alone->contentHash()) << "iteration " << iteration;
        // A probe of the totals themselves, for a readable failure.
        const BinTotals a = shared->totals(VertexKind::Surface, Vec3(0.3f), Vec3(0, 0, 1), 1);
        const BinTotals b = alone->totals(VertexKind::Surface, Vec3(0.3f), Vec3(0, 0, 1), 1);
        EXPECT_EQ(a.count, b.count);
        EXPECT_EQ(a.sum[0], b.sum[0]);
        EXPECT_EQ(a.cost, b.cost);
        const double hash[] = {double(shared->contentHash() >> 11)};
        const std::vector<double> hashes = world().gather(hash);
        EXPECT_EQ(hashes[0], hashes[1]) << "the ranks' caches differ after iteration " << iteration;
    }
    // The cap bit: the cache stopped below what three iterations of splats would split.
    EXPECT_LE(shared->nodeCount(), size_t(49));
    EXPECT_GE(shared->nodeCount(), size_t(42)) << "the splats did not fill the cap";
}

SessionResult renderOn(const ProcessGroup* group, const Scene& scene, const std::string& rrs,
                       int spp, uint64_t seed, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    SessionOptions options;
    options.spp = spp;
    options.rrs = rrs;
    options.seed = seed;
    options.threads = threads;
    options.group = group;
    return runRenderSession(scene, options, nullptr);
}

// The largest difference between two images of the same samples, relative to the second
// (summed in another order, they differ in the last bits only).
double largestRelativeDifference(const Image& a, const Image& b) {
    double worst = 0;
    for (size_t i = 0; i < b.pixels().size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels()[i][c], y = b.pixels()[i][c];
            worst = std::max(worst, std::fabs(x - y) / std::max(1e-3, std::fabs(y)));
        }
    return worst;
}

// Classic RR: two ranks x one thread against one rank x two threads at the same total spp,
// per pixel (z-test with both films' variances). With the same seed the two render the
// same samples (the ranks interleave the passes), so the images are equal up to the order
// of the sums.
TEST(Mpi, ClassicImageAgreesWithOneProcess) {
    const auto scene = loadProjectScene("cornell-spheres.xml", 24);
    const SessionResult split = renderOn(&world(), *scene, "classic", 64, 5, 1);
    EXPECT_EQ(split.stats["processes"]["ranks"], 2);
    EXPECT_EQ(split.stats["spp"]["min"], 64.0);
    if (world().isRoot()) {
        const SessionResult other = renderOn(nullptr, *scene, "classic", 64, 6, 2);
        test::expectFilmsAgree(*split.film, *other.film, "2 ranks against 1 (other seed)");
        const SessionResult same = renderOn(nullptr, *scene, "classic", 64, 5, 2);
        EXPECT_LT(largestRelativeDifference(split.images.color, same.images.color), 1e-5)
            << "the same seed on two ranks renders other samples";
    }
}

// Checkpoints on several ranks split the render into rounds that end at their times; the
// samples do not depend on the rounds (each rank numbers its own passes), so with the same
// seed the final image still equals one process's, and every rank sees the same
// checkpoints with the pooled image.
TEST(Mpi, CheckpointRoundsKeepTheSamples) {
    const auto scene = loadProjectScene("cornell-spheres.xml", 24);
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    SessionOptions options;
    options.spp = 200;
    options.rrs = "classic";
    options.seed = 5;
    options.threads = 1;
    options.group = &world();
    std::vector<double> times, spp;
    options.checkpoints.seconds = {0.01, 0.02, 0.05, 0.1};
    options.checkpoints.callback = [&](const Checkpoint& c) {
        times.push_back(c.target);
        spp.push_back(double(c.spp));
        EXPECT_EQ(c.image.width(), 24);
    };
    const SessionResult split = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(split.stats["spp"]["min"], 200.0);
    const std::vector<double> counts = world().gather(std::vector<double>{double(times.size())});
    EXPECT_EQ(counts[0], counts[1]) << "the ranks took different checkpoints";
    for (size_t i = 1; i < spp.size(); ++i) EXPECT_GE(spp[i], spp[i - 1]);
    if (world().isRoot()) {
        const SessionResult same = renderOn(nullptr, *scene, "classic", 200, 5, 1);
        EXPECT_LT(largestRelativeDifference(split.images.color, same.images.color), 1e-5)
            << "rounds changed the samples";
    }
}

// EARS-RRS in a medium: K renders on two ranks x one thread against K on one rank x two
// threads; per block of 4 x 4 pixels and channel a Welch t-test of the renders' block means
// (a learning image has no per-pixel variance), Sidak-corrected over the blocks. The
// distributed renders must hold identical caches on both ranks after every iteration, and
// must actually have split and rouletted at medium vertices.
TEST(Mpi, EarsRrsImageAgreesWithOneProcessAndCachesMatch) {
    const int size = 16, block = 4, renders = 6, spp = 48;
    const auto scene = loadProjectScene("fog-caustic.xml", size);
    const int blocks = (size / block) * (size / block);
    std::vector<std::vector<double>> split(size_t(blocks * 3)), alone(size_t(blocks * 3));
    auto addBlocks = [&](const Image& image, std::vector<std::vector<double>>& into) {
        for (int b = 0; b < blocks; ++b)
            for (int c = 0; c < 3; ++c) {
                double m = 0;
                const int bx = b % (size / block), by = b / (size / block);
                for (int y = by * block; y < (by + 1) * block; ++y)
                    for (int x = bx * block; x < (bx + 1) * block; ++x) m += image.at(x, y)[c];
                into[size_t(b * 3 + c)].push_back(m / (block * block));
            }
    };
    uint64_t mediumSplits = 0, mediumKills = 0;
    for (int k = 0; k < renders; ++k) {
        const SessionResult r = renderOn(&world(), *scene, "ears-rrs", spp, 100 + uint64_t(k), 1);
        addBlocks(r.images.color, split);
        mediumSplits += r.run.counters.kinds[1].split;
        mediumKills += r.run.counters.kinds[1].killed;
        // The ranks' caches after every iteration.
        std::vector<double> hashes;
        for (const IterationRecord& it : r.iterations) hashes.push_back(double(it.cacheHash >> 11));
        const std::vector<double> both = world().gather(hashes);
        const size_t n = hashes.size();
        EXPECT_GT(n, 3u);
        for (size_t i = 0; i < n; ++i)
            EXPECT_EQ(both[i], both[n + i]) << "render " << k << ", iteration " << i;
    }
    EXPECT_GT(mediumSplits, 0u) << "no medium vertex was split";
    EXPECT_GT(mediumKills, 0u) << "no medium vertex was rouletted";
    if (!world().isRoot()) return;
    for (int k = 0; k < renders; ++k)
        addBlocks(renderOn(nullptr, *scene, "ears-rrs", spp, 200 + uint64_t(k), 2).images.color,
                  alone);
    const double level = sidakLevel(1e-3, double(blocks * 3));
    int failures = 0;
    for (size_t i = 0; i < split.size(); ++i) {
        const MeanEstimate a = meanAndError(split[i]), b = meanAndError(alone[i]);
        const double se =
            std::sqrt(a.standardError * a.standardError + b.standardError * b.standardError);
        if (!(se > 0)) {
            EXPECT_EQ(a.mean, b.mean);
            continue;
        }
        // Welch-Satterthwaite degrees of freedom.
        const double va = a.standardError * a.standardError, vb = b.standardError * b.standardError;
        const double dof =
            (va + vb) * (va + vb) / (va * va / (renders - 1) + vb * vb / (renders - 1));
        const double p = twoSidedStudentP((a.mean - b.mean) / se, dof);
        if (p < level && failures++ < 5)
            ADD_FAILURE() << "block-channel " << i << ": " << a.mean << " +- " << a.standardError
                          << " on two ranks against " << b.mean << " +- " << b.standardError
                          << " on one (p = " << p << ")";
    }
    EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace ears

int main(int argc, char** argv) {
    ears::MpiProcessGroup group(&argc, &argv);
    ears::gGroup = &group;
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
