// No RRS policy biases the image: per-pixel means of classic, ADRRS and EARS agree with a
// high-spp reference rendered without roulette.
//
// The learning methods merge iterations with data-dependent weights, so a render's
// per-pixel variance is not a plain sample variance. Instead each method renders K
// independent images (different seeds); per pixel and channel the K values give a mean and
// a standard error, compared with the reference by Student's t with K - 1 degrees of
// freedom at a Sidak-corrected level.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "media/dense_grid.h"
#include "media/vol_grid.h"
#include "render_test_util.h"

namespace ears {
namespace {

// A small closed box with diffuse walls lit by a small area light under the ceiling,
// with `contents` inside, at `resolution` x `resolution` pixels.
std::string boxScene(const std::string& integrator, int resolution, const std::string& contents) {
    const std::string size = std::to_string(resolution);
    return R"(
<scene version="3.0.0">
  <integrator type=")" +
           integrator + R"("><integer name="max_depth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 0, 3.4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value=")" +
           size + R"("/><integer name="height" value=")" + size + R"("/></film>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.7"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><translate z="-1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.1, 0.1"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.5, 0.1"/></bsdf></shape>)" +
           contents + R"(
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.2"/><rotate x="1" angle="90"/><translate y="0.99"/></transform>
    <emitter type="area"><rgb name="radiance" value="20"/></emitter>
  </shape>
</scene>)";
}

// A rough metal sphere and a diffuse sphere in the box: multiple bounces, glossy and
// diffuse vertices, no caustics.
const std::string kBox = boxScene("path", 10, R"(
  <shape type="sphere"><point name="center" x="-0.4" y="-0.6" z="-0.2"/><float name="radius" value="0.4"/>
    <bsdf type="roughconductor"><float name="alpha" value="0.3"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.45" y="-0.65" z="0.3"/><float name="radius" value="0.35"/>
    <ref id="white"/></shape>)");

// The box filled in part by a scattering medium (a sphere with a null boundary), rendered
// by volpath: EARS and ADRRS then decide at medium vertices too, from the cache's second
// octree, and at surface vertices inside and outside the medium.
const std::string kFoggyBox = boxScene("volpath", 8, R"(
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="1.5, 2, 3"/>
    <rgb name="albedo" value="0.8"/>
    <phase type="hg"><float name="g" value="0.3"/></phase>
  </medium>
  <shape type="sphere"><point name="center" x="0.1" y="-0.3" z="0"/><float name="radius" value="0.6"/>
    <bsdf type="null"/><ref name="interior" id="fog"/></shape>)");

struct Variant {
    const char* method;
    bool withinVertexVariance;            // --split-variance within
    const char* relativeError = nullptr;  // --relative-error (null: the default)
    bool splitRoundingModelled = false;   // --split-rounding model
    uint64_t usableThreshold = 0;         // the cache's (0: the default)
};

// What the variants did at each kind of vertex, summed over their runs.
struct KindActivity {
    double split[2] = {0, 0}, killed[2] = {0, 0};
    // Light samples the pixel-relative roulette dropped before tracing, by the kind of the
    // vertex they leave.
    double lightSamplesRouletted[2] = {0, 0};
    double pooledBinFraction = 0;  // of the cache's medium leaves, summed over the runs
};

// Renders `runs` independent images per variant and t-tests every pixel and channel
// against the reference; returns the split-vertex count of each variant.
std::vector<double> expectAgreesWithReference(const Scene& scene, double referenceSpp,
                                              const std::vector<Variant>& variants, int runs,
                                              int spp,
                                              std::vector<KindActivity>* activity = nullptr) {
    const SessionResult reference = test::renderScene(scene, int(referenceSpp), "none", 1000);
    const Image refMean = reference.film->mean();
    const Image refVar = reference.film->sampleVariance();
    const double pixels = 3.0 * refMean.width() * refMean.height();
    std::vector<double> splits;
    for (const Variant& variant : variants) {
        const char* method = variant.method;
        SCOPED_TRACE(std::string(method) +
                     (variant.withinVertexVariance ? " (within-vertex variance)" : "") +
                     (variant.relativeError
                          ? std::string(" (relative error ") + variant.relativeError + ")"
                          : std::string()) +
                     (variant.splitRoundingModelled ? " (rounding modelled)" : "") +
                     (variant.usableThreshold > 0
                          ? " (usable at " + std::to_string(variant.usableThreshold) + " samples)"
                          : std::string()));
        std::vector<double> sum(size_t(pixels), 0.0), sumSq(size_t(pixels), 0.0);
        double splitVertices = 0, killedVertices = 0;
        KindActivity kinds;
        for (int k = 0; k < runs; ++k) {
            SessionOptions options;
            options.spp = spp;
            options.rrs = method;
            options.withinVertexVariance = variant.withinVertexVariance;
            if (variant.relativeError) options.relativeError = variant.relativeError;
            options.splitRoundingModelled = variant.splitRoundingModelled;
            options.rrDepth = 2;
            // EARS decides from every bin, however few its samples: at these small
            // budgets the default threshold would leave most vertices at factor 1, and
            // the test is of the decisions' unbiasedness.
            options.earsMinSamples = 0;
            if (variant.usableThreshold > 0) options.cacheUsableThreshold = variant.usableThreshold;
            options.seed = uint64_t(k) + 1;
            const SessionResult r = runRenderSession(scene, options, nullptr);
            if (r.stats.contains("cache"))
                kinds.pooledBinFraction +=
                    r.stats["cache"].value("pooled_medium_bin_fraction", 0.0);
            splitVertices += double(r.run.counters.splitVertices());
            killedVertices += double(r.run.counters.killedVertices());
            for (int kind = 0; kind < 2; ++kind) {
                kinds.split[kind] += double(r.run.counters.kinds[size_t(kind)].split);
                kinds.killed[kind] += double(r.run.counters.kinds[size_t(kind)].killed);
                kinds.lightSamplesRouletted[kind] +=
                    double(r.run.counters.kinds[size_t(kind)].lightSamplesRouletted);
            }
            const auto& px = r.images.color.pixels();
            for (size_t i = 0; i < px.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    const double v = px[i][c];
                    EXPECT_TRUE(std::isfinite(v));
                    sum[3 * i + size_t(c)] += v;
                    sumSq[3 * i + size_t(c)] += v * v;
                }
        }
        // The learning methods must actually roulette and split here, or the test proves
        // nothing about them (those with splitting: ADRRS and EARS-RRS, at either kind).
        EXPECT_GT(killedVertices, 0);
        const std::string name = method;
        if (name.find("adrrs") != std::string::npos || name.find("ears-rrs") != std::string::npos) {
            EXPECT_GT(splitVertices, 0);
        }
        splits.push_back(splitVertices);
        if (activity) activity->push_back(kinds);

        const double level = test::sidakLevel(1e-3, pixels);
        int failures = 0;
        for (size_t i = 0; i < refMean.pixels().size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const size_t j = 3 * i + size_t(c);
                const double mean = sum[j] / runs;
                const double var = std::max(0.0, (sumSq[j] - runs * mean * mean) / (runs - 1));
                const double se = std::sqrt(var / runs + refVar.pixels()[i][c] / referenceSpp);
                const double t = (mean - refMean.pixels()[i][c]) / std::max(se, 1e-9);
                const double p = test::twoSidedStudentP(t, runs - 1);
                if (p < level && failures++ < 5)
                    ADD_FAILURE() << method << ": pixel " << i << " channel " << c << " mean "
                                  << mean << " reference " << refMean.pixels()[i][c]
                                  << " t = " << t;
            }
        EXPECT_EQ(failures, 0);
    }
    return splits;
}

TEST(RrsUnbiased, EveryPolicyAgreesWithTheReference) {
    auto scene = test::sceneFromXml(kBox);
    // 256 spp per run: the learning methods roulette hard in dark pixels (q down to 0.05,
    // weights up to 20x per vertex), so a run's pixel mean is heavy-tailed at low spp and a
    // t-test on 24 runs would be invalid (at 48 spp the corner pixel's rare bright paths
    // are simply not seen yet). At 256 spp the run means are close enough to normal.
    const std::vector<double> splits =
        expectAgreesWithReference(*scene, 20000,
                                  {{"classic", false},
                                   {"adrrs", false},
                                   {"ears-rrs", false, "offset"},
                                   {"ears-rrs", true, "offset"},
                                   {"ears-rrs", true},
                                   {"ears-rrs", true, nullptr, true}},
                                  24, 256);
    // Same seeds as the variant before each: unless the within-vertex variance (with the
    // authors' relative error, which splits more in this dark box) and then the default
    // relative error and then the modelled rounding changed some factor, the runs would be
    // identical and that variant would test nothing new.
    EXPECT_NE(splits[3], splits[2]);
    EXPECT_NE(splits[4], splits[3]);
    EXPECT_NE(splits[5], splits[4]);
}

// A method's name per kind: "S/M" or one name for both.
std::string kindMethod(const std::string& method, int kind) {
    const size_t slash = method.find('/');
    if (slash == std::string::npos) return method;
    return kind == 0 ? method.substr(0, slash) : method.substr(slash + 1);
}

// Every variant must have rouletted at the medium vertices, and the splitting methods
// split there too: an image that is right because medium vertices were never touched
// proves nothing about them.
void expectMediumVerticesWereDecided(const std::vector<Variant>& variants,
                                     const std::vector<KindActivity>& activity) {
    ASSERT_EQ(variants.size(), activity.size());
    for (size_t v = 0; v < variants.size(); ++v) {
        const std::string medium = kindMethod(variants[v].method, 1);
        SCOPED_TRACE(variants[v].method);
        if (medium == "none") {
            EXPECT_EQ(activity[v].killed[1], 0);
            EXPECT_EQ(activity[v].split[1], 0);
            continue;
        }
        EXPECT_GT(activity[v].killed[1], 0);
        if (medium == "adrrs" || medium == "ears-rrs") {
            EXPECT_GT(activity[v].split[1], 0);
        }
        const std::string surface = kindMethod(variants[v].method, 0);
        if (surface == "classic" || surface == "none" || surface == "adrr" ||
            surface == "ears-rr") {
            EXPECT_EQ(activity[v].split[0], 0)
                << "a method without splitting split a surface vertex";
        }
    }
}

TEST(RrsUnbiased, VolumetricPathsAgreeWithTheReference) {
    auto scene = test::sceneFromXml(kFoggyBox);
    ASSERT_TRUE(scene->hasMedia());
    // Chromatic sigma_t; every method, and one per kind each way.
    const std::vector<Variant> variants = {
        {"classic", false},          {"adrr", false},           {"adrrs", false},
        {"ears-rr", false},          {"ears-rrs", false},       {"classic/ears-rrs", false},
        {"ears-rrs/classic", false}, {"adrrs/ears-rrs", false}, {"ears-rrs/none", false}};
    std::vector<KindActivity> activity;
    expectAgreesWithReference(*scene, 20000, variants, 16, 256, &activity);
    expectMediumVerticesWereDecided(variants, activity);
}

// A grid medium (a density ramp read from a .vol file, walked through its majorant grid)
// and an emissive one (an absorbing-and-scattering medium that glows).
TEST(RrsUnbiased, GridAndEmissiveMediaAgreeWithTheReference) {
    const std::string dir = ::testing::TempDir();
    const int n = 8;
    std::vector<float> density;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) density.push_back(0.2f + 3.0f * float(x + y) / (2 * n));
    const std::string volPath = dir + "/rrs_unbiased_ramp.vol";
    writeVolFile(volPath, DenseGrid(n, n, n, 1, density),
                 Bounds3{Vec3(-0.7f, -0.9f, -0.7f), Vec3(0.7f, 0.5f, 0.7f)});
    const std::string grid = boxScene("volpath", 8,
                                      R"(
  <medium type="heterogeneous" id="smoke">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value=")" +
                                          volPath +
                                          R"("/></volume>
    <rgb name="albedo" value="0.9, 0.8, 0.7"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
  </medium>
  <shape type="cube"><transform name="to_world"><scale x="0.7" y="0.7" z="0.7"/><translate y="-0.2"/></transform>
    <bsdf type="null"/><ref name="interior" id="smoke"/></shape>)");
    const std::string glow = boxScene("volpath", 8, R"(
  <medium type="heterogeneous" id="glow">
    <volume name="sigma_t" type="constvolume"><rgb name="value" value="1.2"/>
      <transform name="to_world"><scale x="2" y="2" z="2"/><translate x="-1" y="-1" z="-1"/></transform></volume>
    <rgb name="albedo" value="0.6"/>
    <volume name="radiance" type="constvolume"><rgb name="value" value="2, 1, 0.5"/></volume>
    <phase type="isotropic"/>
  </medium>
  <shape type="sphere"><point name="center" x="0" y="-0.4" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="null"/><ref name="interior" id="glow"/></shape>)");
    // The last variant makes bins usable at 50 samples: at this budget the grid's medium
    // nodes then choose between their bins and all directions pooled
    // (rrs/direction_pooling.h), and most of them pool, so its images test pooled decisions.
    // Every method, the two pairs that mix classic RR and EARS-RRS, and (last) pooling.
    const std::vector<Variant> variants = {{"classic", false},
                                           {"adrr", false},
                                           {"adrrs", false},
                                           {"ears-rr", false},
                                           {"ears-rrs", false},
                                           {"classic/ears-rrs", false},
                                           {"ears-rrs/classic", false},
                                           {"ears-rrs", true, nullptr, false, 50}};
    for (const std::string& xml : {grid, glow}) {
        auto scene = test::sceneFromXml(xml);
        ASSERT_TRUE(scene->hasMedia());
        std::vector<KindActivity> activity;
        expectAgreesWithReference(*scene, 20000, variants, 16, 256, &activity);
        expectMediumVerticesWereDecided(variants, activity);
        // No node of these small renders has a usable pooled estimate at the default
        // threshold; the isotropic glow has one bin, which pooling would not change.
        EXPECT_EQ(activity[4].pooledBinFraction, 0);  // ears-rrs at the default threshold
        if (xml == grid) {
            EXPECT_GT(activity.back().pooledBinFraction / 16, 0.1) << "mean over the runs";
        }
        // Light samples under EARS were rouletted relative to the pixel at the kind of
        // vertex EARS decided, and none under classic RR: the images test that roulette too.
        for (size_t v = 0; v < variants.size(); ++v)
            for (int kind = 0; kind < 2; ++kind) {
                SCOPED_TRACE(std::string(variants[v].method) + (kind ? ", medium" : ", surface"));
                if (kindMethod(variants[v].method, kind) == "classic")
                    EXPECT_EQ(activity[v].lightSamplesRouletted[kind], 0);
                else
                    EXPECT_GT(activity[v].lightSamplesRouletted[kind], 0);
            }
    }
}

}  // namespace
}  // namespace ears
