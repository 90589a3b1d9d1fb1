// The fixed cost of a camera sample (render/sample_overhead.h): the robust fit of time
// against counted cost, the meter, and `--cost time` in a learning render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "render/render_session.h"
#include "render/sample_overhead.h"
#include "render_test_util.h"

namespace ears {
namespace {

// Samples whose time is (a + b cost) (1 + e), e ~ N(0, 0.1), costs spread like path lengths
// (geometric, 1 to ~60 rays), plus `preempted` of them delayed by 10^4 times the time of a
// one-ray sample (a preemption: a time slice of another process).
std::vector<TimedSample> syntheticSamples(double a, double b, size_t n, double preempted,
                                          uint32_t seed) {
    std::mt19937 rng(seed);
    std::geometric_distribution<int> extraRays(0.15);
    std::normal_distribution<double> noise(0.0, 0.1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<TimedSample> samples(n);
    for (TimedSample& s : samples) {
        const double cost = 1.0 + std::min(extraRays(rng), 60);
        double ticks = (a + b * cost) * std::max(0.2, 1.0 + noise(rng));
        if (u(rng) < preempted) ticks += 1e4 * (a + b);
        s = {float(cost), float(ticks)};
    }
    return samples;
}

// Over independent replicas the fit's mean is the true a / b = 3 within four standard
// errors of the replicas' spread (the trimmed bins cut a sliver of the noise's upper tail
// too, a bias far below that), although 0.2 % of the samples are preemptions that move a
// plain least-squares intercept far away (checked on the same data).
TEST(SampleOverhead, TheFitRecoversTheFixedCostDespitePreemptions) {
    const double a = 300, b = 100;
    const int replicas = 20;
    double sum = 0, sumSq = 0, plainSum = 0;
    for (int r = 0; r < replicas; ++r) {
        const std::vector<TimedSample> samples =
            syntheticSamples(a, b, 20000, 0.002, 1234u + uint32_t(r));
        const double k = fixedSampleCost(samples);
        sum += k;
        sumSq += k * k;
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (const TimedSample& s : samples) {
            sx += s.cost;
            sy += s.ticks;
            sxx += double(s.cost) * s.cost;
            sxy += double(s.cost) * s.ticks;
        }
        const double n = double(samples.size());
        const double slope = (sxy - sx * sy / n) / (sxx - sx * sx / n);
        plainSum += (sy - slope * sx) / n / slope;
    }
    const double mean = sum / replicas;
    const double sd = std::sqrt(std::max(sumSq / replicas - mean * mean, 0.0));
    const double standardError = sd / std::sqrt(double(replicas - 1));
    EXPECT_GT(standardError, 0);
    EXPECT_NEAR(mean, a / b, 4 * standardError + 1e-9) << "sd " << sd;
    EXPECT_LT(sd, 0.5);  // the fit is useful: a fixed cost of 3 rays is told from 0 and 6
    EXPECT_GT(std::abs(plainSum / replicas - a / b),
              1.0);  // what dropping the preempted guards against
}

TEST(SampleOverhead, TheFitIsZeroWhereItIsUndefined) {
    EXPECT_EQ(fixedSampleCost({}), 0);
    EXPECT_EQ(fixedSampleCost(syntheticSamples(300, 100, 500, 0, 1)), 0);  // too few
    std::vector<TimedSample> oneCost(5000, TimedSample{4, 1000});
    EXPECT_EQ(fixedSampleCost(oneCost), 0);
    // Time proportional to cost: no fixed part.
    std::vector<TimedSample> proportional;
    for (int i = 0; i < 5000; ++i)
        proportional.push_back({float(1 + i % 20), float(50 * (1 + i % 20))});
    EXPECT_EQ(fixedSampleCost(proportional), 0);
    // Time falling with cost: no meaningful slope.
    std::vector<TimedSample> falling;
    for (int i = 0; i < 5000; ++i)
        falling.push_back({float(1 + i % 20), float(1000 - 10 * (i % 20))});
    EXPECT_EQ(fixedSampleCost(falling), 0);
    // Non-finite samples are dropped, not propagated.
    std::vector<TimedSample> withNaN = syntheticSamples(300, 100, 5000, 0, 2);
    withNaN.push_back({NAN, 1});
    withNaN.push_back({1, INFINITY});
    EXPECT_TRUE(std::isfinite(fixedSampleCost(withNaN)));
}

// Tiles merge concurrently; an iteration's end fits what it has, then starts afresh.
TEST(SampleOverhead, TheMeterPoolsThreadsAndStartsEachIterationAfresh) {
    SampleOverheadMeter meter(4);
    EXPECT_EQ(meter.stride(), 4);
    const std::vector<TimedSample> all = syntheticSamples(200, 100, 16000, 0, 7);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int tile = 0; tile < 8; ++tile) {
                const size_t begin = size_t(t) * 4000 + size_t(tile) * 500;
                std::vector<TimedSample> local(all.begin() + long(begin),
                                               all.begin() + long(begin + 500));
                meter.merge(local);
                EXPECT_TRUE(local.empty());
            }
        });
    for (std::thread& t : threads) t.join();
    const double k = meter.endIteration();
    EXPECT_DOUBLE_EQ(k, fixedSampleCost(all));  // the fit ignores the merge order
    EXPECT_GT(k, 1.0);
    EXPECT_DOUBLE_EQ(meter.last(), k);
    EXPECT_EQ(meter.endIteration(), 0);  // nothing timed since
}

// An iteration that times more samples than the meter keeps is represented by a uniform
// subset, not by its first tiles: here the samples arrive in cost order (as tiles of a
// cheap sky before a costly floor would), and the fit still sees every cost. (A meter
// that kept the first kMaxSamples would see cost 1 alone, and fit nothing.)
TEST(SampleOverhead, ALongIterationIsSampledUniformly) {
    std::vector<TimedSample> all =
        syntheticSamples(200, 100, 4 * SampleOverheadMeter::kMaxSamples, 0, 11);
    std::sort(all.begin(), all.end(),
              [](const TimedSample& a, const TimedSample& b) { return a.cost < b.cost; });
    SampleOverheadMeter meter;
    for (size_t begin = 0; begin < all.size(); begin += 256) {
        std::vector<TimedSample> tile(all.begin() + long(begin), all.begin() + long(begin + 256));
        meter.merge(tile);
    }
    // The subset's fit has the spread of a fit over kMaxSamples samples: well within 0.2
    // of the true 2 (the replicas above give a standard deviation of 0.06 at 20,000).
    EXPECT_NEAR(meter.endIteration(), 2.0, 0.2);
}

const char* kFog64 = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="64"/></film>
  </sensor>
  <medium type="homogeneous" id="m"><rgb name="sigma_t" value="1.5"/><rgb name="albedo" value="0.9"/></medium>
  <shape type="sphere"><float name="radius" value="1"/><bsdf type="null"/><ref name="interior" id="m"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="10" y="10"/><translate z="-1.5"/></transform>
    <bsdf type="diffuse"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)";

// A learning render with `--cost time` times its camera samples and reports each
// iteration's fixed cost (finite, >= 0, within C); whether it is positive depends on the
// machine and the scene (here, with every ray shading a hit, it can be ~0). The other models
// measure nothing. ImageStatisticsTest.SampleOverheadIsAddedToC checks the arithmetic.
TEST(SampleOverhead, TheTimeModelReportsTheFixedCostOfEveryIteration) {
    auto scene = test::sceneFromXml(kFog64);
    SessionOptions options;
    options.spp = 24;
    options.rrs = "ears-rrs";
    options.seed = 5;
    options.cost = "time";
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    EXPECT_EQ(r.stats["cost_model"]["mode"], "time");
    ASSERT_FALSE(r.stats["iterations"].empty());
    for (const auto& it : r.stats["iterations"]) {
        const double overhead = it["sample_overhead"].get<double>();
        EXPECT_TRUE(std::isfinite(overhead));
        EXPECT_GE(overhead, 0);
        EXPECT_GE(it["cost"].get<double>(), overhead + 1.0);  // at least the camera ray
    }
    for (const char* other : {"rays", "work"}) {
        options.cost = other;
        const SessionResult plain = runRenderSession(*scene, options, nullptr);
        for (const auto& it : plain.stats["iterations"])
            EXPECT_EQ(it["sample_overhead"].get<double>(), 0) << other;
    }
}

}  // namespace
}  // namespace ears
