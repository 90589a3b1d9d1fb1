// What rendering on several processes adds, checked on one process: the shares of an spp
// budget, the learning schedule scaled by the process count, and the single-process group
// (whose collectives are identities). The collectives themselves run on two ranks in
// tests/mpi/.
#include <gtest/gtest.h>

#include <numeric>

#include "render/distributed_render.h"
#include "render/film.h"
#include "render/learning_render.h"

namespace ears {
namespace {

TEST(DistributedRender, PassSharesAddUpAndInterleave) {
    for (int size : {1, 2, 3, 7})
        for (int passes : {0, 1, 2, 5, 64, 1001}) {
            int total = 0;
            for (int rank = 0; rank < size; ++rank) {
                const int share = passShare(passes, rank, size);
                // Rank r renders the global passes r, r + size, ... below `passes`.
                int expected = 0;
                for (int p = rank; p < passes; p += size) ++expected;
                EXPECT_EQ(share, expected) << passes << " passes, rank " << rank << " of " << size;
                total += share;
            }
            EXPECT_EQ(total, passes);
        }
}

TEST(DistributedRender, LearningScheduleScalesWithProcesses) {
    const long long megapixel = 1024 * 1024;
    for (int processes : {1, 2, 4})
        for (int spp : {1, 7, 64, 1000}) {
            const std::vector<int> sizes = learningSppSchedule(spp, megapixel, processes);
            EXPECT_EQ(std::accumulate(sizes.begin(), sizes.end(), 0), spp);
            // From 1 Mpx up, every iteration but the stretched last one is
            // processes * 2^floor(i / 8) spp.
            for (size_t i = 0; i + 1 < sizes.size(); ++i)
                EXPECT_EQ(sizes[i], processes << (i / 8)) << spp << " spp, " << processes;
        }
    EXPECT_EQ(learningSppSchedule(64, megapixel, 1), learningSppSchedule(64, megapixel));
}

TEST(DistributedRender, OneProcessIsAnIdentity) {
    const ProcessGroup& one = singleProcess();
    EXPECT_FALSE(one.distributed());
    std::vector<double> v = {1.5, -2.0};
    one.sum(v);
    one.maximum(v);
    one.broadcast(v);
    EXPECT_EQ(v, (std::vector<double>{1.5, -2.0}));
    EXPECT_EQ(one.gather(v), v);

    Film film(2, 2, false);
    film.addSample(1, 1, Rgb(3.0f));
    film.sumOver(one);
    EXPECT_EQ(film.sampleCount(1, 1), 1u);
    EXPECT_EQ(film.mean().at(1, 1), Rgb(3.0f));

    RenderRun run;
    run.counters.cameraRays = 12;
    run.passes = 3;
    const RenderRun pooled = pooledRun(run, one);
    EXPECT_EQ(pooled.counters.cameraRays, 12u);
    EXPECT_EQ(pooled.passes, 3);
}

}  // namespace
}  // namespace ears
