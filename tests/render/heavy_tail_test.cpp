// Issue 12, heavy tails: EARS-RRS on a 16x16 albedo-1 fog box at 64 spp was reported to
// give image means from 0.023 to 0.071 over nine runs where classic RR gave 0.057-0.066.
// Thirty independent runs per method on such boxes (a large light inside the box and a
// small bright one) show no bias and a run-to-run spread of at most 1.7x classic RR's
// standard deviation (docs/rrs.md). This test keeps it so:
//  * each learning method's mean over the runs agrees with classic RR's (Welch t-test);
//  * its run-to-run variance is not above 9x classic RR's (a 3x standard deviation; the
//    report was about 5x): a one-sided F-test of var_method / (9 var_classic).
// Levels are Sidak-corrected over all checks so that a correct renderer fails with
// probability 1e-3 in total.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "render_test_util.h"
#include "support/statistics.h"

namespace ears {
namespace {

const char* kFogBox = R"(
<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="1"/><rgb name="albedo" value="1"/>
    <phase type="isotropic"/>
  </medium>
  <shape type="cube"><bsdf type="null"/><ref name="interior" id="fog"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="$size"/><rotate x="1" angle="90"/><translate y="0.9"/></transform>
    <emitter type="area"><rgb name="radiance" value="$radiance"/></emitter>
  </shape>
</scene>)";

double imageMean(const SessionResult& r) {
    double sum = 0;
    for (const Rgb& p : r.images.color.pixels()) sum += p.average();
    return sum / double(r.images.color.pixels().size());
}

struct RunStatistics {
    double mean = 0, variance = 0;
    int runs = 0;
};

RunStatistics runMeans(const Scene& scene, const std::string& rrs, int runs) {
    std::vector<double> m;
    for (int seed = 1; seed <= runs; ++seed)
        m.push_back(imageMean(test::renderScene(scene, 64, rrs, uint64_t(seed))));
    RunStatistics s;
    s.runs = runs;
    for (double v : m) s.mean += v / runs;
    for (double v : m) s.variance += (v - s.mean) * (v - s.mean) / (runs - 1);
    return s;
}

// P(F > f) for F with (d1, d2) degrees of freedom.
double fSurvival(double f, double d1, double d2) {
    return test::regularizedBeta(d2 / 2, d1 / 2, d2 / (d2 + d1 * f));
}

TEST(HeavyTails, LearningMethodsOnAWhiteFogBoxAreUnbiasedAndNotHeavyTailed) {
    const std::vector<std::map<std::string, std::string>> lights = {
        {{"size", "0.5"}, {"radiance", "10"}}, {{"size", "0.05"}, {"radiance", "100"}}};
    const char* methods[] = {"ears-rrs", "adrrs"};
    const int runs = 30;
    const double level = test::sidakLevel(1e-3, double(lights.size()) * 2 * 2);
    for (const auto& light : lights) {
        auto scene = test::sceneFromXml(kFogBox, light);
        const RunStatistics classic = runMeans(*scene, "classic", runs);
        ASSERT_GT(classic.variance, 0.0);
        for (const char* method : methods) {
            const std::string what = std::string(method) + ", light " + light.at("size");
            const RunStatistics s = runMeans(*scene, method, runs);
            const double se = std::sqrt(s.variance / runs + classic.variance / runs);
            const double t = (s.mean - classic.mean) / se;
            // Welch-Satterthwaite degrees of freedom.
            const double a = s.variance / runs, b = classic.variance / runs;
            const double dof = sqr(a + b) / (sqr(a) / (runs - 1) + sqr(b) / (runs - 1));
            EXPECT_GT(test::twoSidedStudentP(t, dof), level)
                << what << ": mean " << s.mean << " against classic " << classic.mean;
            const double f = s.variance / (9 * classic.variance);
            EXPECT_GT(fSurvival(f, runs - 1, runs - 1), level)
                << what << ": run-to-run sd " << std::sqrt(s.variance) << " against classic "
                << std::sqrt(classic.variance);
        }
    }
}

}  // namespace
}  // namespace ears
