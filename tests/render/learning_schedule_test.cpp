// The iterations of a learning render under an spp budget (render/learning_render.h):
// large enough for a V that can steer the next iteration, small enough that pre-training
// stays a small part of the budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "render/learning_render.h"
#include "render_test_util.h"

namespace ears {
namespace {

TEST(LearningSchedule, IterationsHoldAMillionSamplesOnSmallImages) {
    // A 1-spp iteration of a 128x128 image has 16,384 samples: too few for a V that can
    // steer the next iteration (learning_render.h). Iterations start at the fewest spp
    // that give kMinIterationSamples, at most 1/64 of the budget, a multiple of the
    // process count.
    for (long long pixels : {1LL, 160LL * 120, 128LL * 128, 1000LL * 1000, 4096LL * 4096})
        for (int processes : {1, 3})
            for (int spp : {1, 50, 64, 65, 1000, 4096, 100000}) {
                const std::vector<int> sizes = learningSppSchedule(spp, pixels, processes);
                ASSERT_FALSE(sizes.empty());
                EXPECT_EQ(std::accumulate(sizes.begin(), sizes.end(), 0), spp);
                long long base = (kMinIterationSamples + pixels - 1) / pixels;
                base = std::min(base, std::max(1LL, spp / kBaseIterationsPerBudget));
                base =
                    (std::max<long long>(base, processes) + processes - 1) / processes * processes;
                for (size_t i = 0; i + 1 < sizes.size(); ++i)
                    EXPECT_EQ(sizes[i], base << (i / 8)) << pixels << " px, " << spp << " spp";
                // Only a budget below one base iteration has an iteration below it.
                for (int size : sizes)
                    EXPECT_TRUE(size >= base || (sizes.size() == 1 && size == spp))
                        << pixels << " px, " << spp << " spp";
            }
    // 128x128: 64 spp hold 2^20 samples; a 512-spp budget caps the base at 8.
    EXPECT_EQ(learningSppSchedule(8192, 128 * 128)[0], 64);
    EXPECT_EQ(learningSppSchedule(8192, 128 * 128, 3)[0], 66);
    EXPECT_EQ(learningSppSchedule(512, 128 * 128)[0], 8);
    // minSamples = 1: the authors' 1-spp start.
    EXPECT_EQ(learningSppSchedule(8192, 128 * 128, 1, 1)[0], 1);
}

// The session follows the schedule and records its minimum; the option overrides it.
TEST(LearningSchedule, TheSessionRendersTheScheduleAndRecordsIt) {
    auto scene = test::sceneFromXml(R"(
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <shape type="sphere"><bsdf type="diffuse"/></shape>
  <emitter type="constant"/>
</scene>)");
    SessionOptions options;
    options.spp = 640;
    options.rrs = "ears-rrs";
    options.seed = 5;
    const auto sizes = [](const SessionResult& r) {
        std::vector<int> s;
        for (const IterationRecord& it : r.iterations) s.push_back(it.spp);
        return s;
    };
    // 16x16: 4096 spp would hold 2^20 samples; 640 / 64 caps the base at 10.
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(sizes(r), learningSppSchedule(640, 256));
    EXPECT_EQ(sizes(r).front(), 10);
    EXPECT_EQ(r.stats["min_iteration_samples"].get<long long>(), kMinIterationSamples);
    options.minIterationSamples = 1;
    const SessionResult authors = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(sizes(authors), learningSppSchedule(640, 256, 1, 1));
    EXPECT_EQ(sizes(authors).front(), 1);
    EXPECT_EQ(authors.stats["min_iteration_samples"].get<long long>(), 1);
    // A time budget records none (its iterations last seconds).
    options.spp.reset();
    options.seconds = 0.05;
    EXPECT_FALSE(
        runRenderSession(*scene, options, nullptr).stats.contains("min_iteration_samples"));
}

}  // namespace
}  // namespace ears
