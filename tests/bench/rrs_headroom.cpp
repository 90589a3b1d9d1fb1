// How much any Russian roulette and splitting could gain on a scene: the part of the pixel
// variance and the cost that no RRS decision can touch.
//
// Every RRS method here decides first at the first smooth vertex of depth >= 2 (ADRRS, and
// EARS by default; docs/rrs.md). What the path did before that vertex (the camera ray, the
// first vertex's light sample and direction, the tracking to the second vertex) is the
// same whatever the method, but for the rule by which light samples roulette their shadow
// walks: here the learning methods', relative to the pixel (the reference). And each
// method is unbiased given that prefix. So for every method with that rule
//     V >= V1 = Var(E[estimate | prefix])   and   C >= C1 = the prefix's rays,
// and the efficiency 1 / (V C) of any RRS is at most 1 / (V1 C1) (a loose bound: reaching
// V1 takes infinitely many continuations).
//
// V1 is measured by splitting every camera sample into n continuations at that vertex
// (render/prefix_variance.h has the estimator). After it, classic RR and the shadow-walk
// roulette read each continuation's own weight, as on an unsplit path. Variances are
// relative to a reference image, as relMSE (image_error). The tool also reports one
// continuation's variance E[w] and rays C2, so V1's share of the unsplit variance,
// V1 + E[w], and the prefix's share of the unsplit rays, C1 + C2.
//
//   rrs_headroom scene.xml reference.exr [--spp K] [--branches N] [--split-depth D]
//                [--seed S] [--threads T]
//
// prints JSON: V1 with its standard error over the pixels, E[w], C1, C2, and their shares.
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "core/rng.h"
#include "render/integrator.h"
#include "render/prefix_variance.h"
#include "rrs/image_statistics.h"
#include "rrs/policy.h"
#include "rrs/weight_window.h"
#include "scene/loader.h"
#include "scene/pixel_filter.h"
#include "scene/scene.h"

using namespace ears;

namespace {

// What the split vertex of the camera sample being traced recorded. The integrator runs
// one camera sample on one thread, its continuations depth first, so a thread-local
// record per sample suffices.
struct SplitRecord {
    bool split = false;     // the split vertex has been met
    bool recorded = false;  // its continuations' statistics arrived
    // The split vertex, to tell its record() from those of the vertices in its subtree
    // (a pass-through keeps the depth, so a vertex inside may share it).
    int depth = 0;
    Vec3 position;
    VertexKind kind = VertexKind::Surface;
    double withinVariance = 0;  // w: one continuation's relative variance, estimated
    double subtreeCost = 0;     // the rays of its n continuations
};
thread_local SplitRecord tlsSplit;

// Splits the first decided vertex of depth >= splitDepth into n continuations; classic RR
// everywhere else. Reports "learns" so that the integrator hands the split vertex's
// continuation sums to record().
class SplitOncePolicy final : public RrsPolicy {
public:
    SplitOncePolicy(int branches, int splitDepth) : branches_(branches), splitDepth_(splitDepth) {
        usesAlbedo_ = true;  // classic RR reads it
    }
    std::string name() const override { return "split-once"; }
    bool learns() const override { return true; }
    // Shadow walks roulette as the learning methods' do after pre-training, relative to the
    // pixel (here the reference), so that the prefix's light sample is theirs. After the
    // split each continuation's weight carries the split's 1 / n, so the edge is divided by
    // n: a continuation's light samples then roulette as an unsplit path's would.
    bool needsPixelEstimate() const override { return true; }
    float shadowRouletteEdge(VertexKind) const override {
        const float edge = float(WeightWindow{}.lower);
        return tlsSplit.split ? edge / float(branches_) : edge;
    }
    float factor(const VertexContext& ctx) const override {
        if (!tlsSplit.split && ctx.depth >= splitDepth_ && ctx.smooth) {
            tlsSplit.split = true;
            tlsSplit.depth = ctx.depth;
            tlsSplit.position = ctx.position;
            tlsSplit.kind = ctx.kind;
            return float(branches_);
        }
        if (!tlsSplit.split) return classic_.factor(ctx);
        // Before the split the camera sample is one path, so every vertex after it is in
        // the split's subtree. Classic RR there reads the continuation's own weight: its
        // throughput carries the split's 1 / n, which would otherwise make classic roulette
        // every continuation hard.
        VertexContext own = ctx;
        own.throughput = ctx.throughput * float(branches_);
        return classic_.factor(own);
    }
    void record(const VertexContext& ctx, const Rgb& lrSum, const Rgb& lrSumSq, double cost,
                int n) override {
        if (!tlsSplit.split || tlsSplit.recorded || ctx.depth != tlsSplit.depth ||
            ctx.kind != tlsSplit.kind || !(ctx.position == tlsSplit.position))
            return;
        tlsSplit.recorded = true;
        tlsSplit.subtreeCost = cost;
        // Contributions relative to the reference: relativeWeight x Lr per channel. n < 2:
        // the splitting budget refused the split (w = 0).
        tlsSplit.withinVariance = continuationSampleVariance(lrSum, lrSumSq, n, ctx.relativeWeight);
    }

private:
    int branches_, splitDepth_;
    ClassicRrPolicy classic_;
};

struct Totals {
    double cost = 0, subtreeCost = 0;
    uint64_t samples = 0, splitSamples = 0;
    // Camera samples whose estimate the integrator found non-finite (it counts them as 0),
    // or whose w is: their w is left out.
    uint64_t nonFinite = 0;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The variance and cost no RRS decision can touch (docs/performance.md)"};
    std::string scenePath, referencePath;
    int spp = 16, branches = 32, splitDepth = 2, threads = 0;
    uint64_t seed = 7;
    app.add_option("scene", scenePath, "Scene file")->required();
    app.add_option("reference", referencePath, "Reference image (EXR) of the same size")
        ->required();
    app.add_option("--spp", spp, "Camera samples per pixel")->check(CLI::Range(2, 1 << 20));
    app.add_option("--branches", branches, "Continuations at the split vertex")
        ->check(CLI::Range(2, 4096));
    app.add_option("--split-depth", splitDepth, "Depth of the first decided vertex")
        ->check(CLI::Range(1, 64));
    app.add_option("--seed", seed, "Seed");
    app.add_option("--threads", threads, "Threads (default all)");
    CLI11_PARSE(app, argc, argv);
    const int nThreads = threads > 0 ? threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(nThreads));
    setLogQuiet(true);

    try {
        const Image reference = readImage(referencePath);
        LoadOptions load;
        load.filmWidth = reference.width();
        load.filmHeight = reference.height();
        auto scene = loadScene(scenePath, load);
        const int width = scene->film.width, height = scene->film.height;
        if (width != reference.width() || height != reference.height())
            throw InputError(referencePath + ": reference is " + std::to_string(reference.width()) +
                             "x" + std::to_string(reference.height()) + ", the film " +
                             std::to_string(width) + "x" + std::to_string(height));

        SplitOncePolicy policy(branches, splitDepth);
        PathSettings ps;
        ps.maxDepth = scene->integrator.maxDepth;
        ps.hideEmitters = scene->integrator.hideEmitters;
        ps.strictNormals = scene->integrator.strictNormals;
        const auto integrator = scene->hasMedia() ? makeVolPathIntegrator(*scene, policy, ps)
                                                  : makePathIntegrator(*scene, policy, ps);
        const Camera& camera = scene->camera();
        const PixelFilter filter(scene->film.filter);

        std::vector<PixelSplitVariance> pixelVariances(size_t(width) * size_t(height));
        tbb::enumerable_thread_specific<Totals> perThread;
        tbb::parallel_for(
            tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
                Totals& t = perThread.local();
                RenderCounters counters;
                for (int y = rows.begin(); y < rows.end(); ++y)
                    for (int x = 0; x < width; ++x) {
                        const Rgb scale = relativeErrorScale(reference.at(x, y));
                        double sum[3] = {0, 0, 0}, sumSq[3] = {0, 0, 0}, within = 0;
                        for (int k = 0; k < spp; ++k) {
                            // The camera samples of a render with this seed.
                            Pcg32 rng = cameraSampleRng(
                                seed, uint64_t(y) * uint64_t(width) + uint64_t(x), uint64_t(k));
                            const PixelSample fs = filter.samplePixel(x, y, rng.next2D());
                            CameraSampleInput in;
                            in.ray = camera.generateRay(fs.filmPosition);
                            in.relativeScale = scale;
                            tlsSplit = SplitRecord{};
                            const uint64_t nonFiniteBefore = counters.nonFiniteSamples;
                            CameraSampleResult s = integrator->sample(in, rng, counters);
                            s.radiance *= fs.weight;
                            const bool finite = counters.nonFiniteSamples == nonFiniteBefore &&
                                                std::isfinite(tlsSplit.withinVariance);
                            if (!finite) ++t.nonFinite;
                            for (int c = 0; c < 3; ++c) {
                                const double v = double(s.radiance[c]) * scale[c];
                                sum[c] += v;
                                sumSq[c] += v * v;
                            }
                            t.cost += s.cost;
                            ++t.samples;
                            if (tlsSplit.recorded) {
                                ++t.splitSamples;
                                t.subtreeCost += tlsSplit.subtreeCost;
                                // The filter weight scales the whole estimate, continuations
                                // included (1 for a box filter).
                                if (finite)
                                    within +=
                                        tlsSplit.withinVariance * double(fs.weight * fs.weight);
                            }
                        }
                        double var = 0;
                        for (int c = 0; c < 3; ++c)
                            var += (sumSq[c] - sum[c] * sum[c] / spp) / (spp - 1);
                        pixelVariances[size_t(y) * size_t(width) + size_t(x)] = {var / 3.0,
                                                                                 within / spp};
                    }
            });
        Totals all;
        for (const Totals& t : perThread) {
            all.cost += t.cost;
            all.subtreeCost += t.subtreeCost;
            all.samples += t.samples;
            all.splitSamples += t.splitSamples;
            all.nonFinite += t.nonFinite;
        }
        const PrefixVarianceEstimate e =
            estimatePrefixVariance(std::move(pixelVariances), branches);
        const double samples = double(all.samples);
        const double v1 = e.v1, meanWithin = e.continuationVariance;
        const double cost = all.cost / samples;
        const double c1 = (all.cost - all.subtreeCost) / samples;  // rays before the split
        const double c2 = all.subtreeCost / samples / branches;    // one continuation's rays
        const double unsplitV = v1 + meanWithin, unsplitC = c1 + c2;
        nlohmann::json out;
        out["scene"] = scenePath;
        out["reference"] = referencePath;
        out["resolution"] = {width, height};
        out["spp"] = spp;
        out["branches"] = branches;
        out["split_depth"] = splitDepth;
        out["seed"] = seed;
        out["split_samples_fraction"] = double(all.splitSamples) / samples;
        out["non_finite_samples"] = all.nonFinite;
        out["variance_with_split"] = e.splitVariance;
        out["v1"] = v1;
        out["v1_standard_error"] = e.v1StandardError;
        out["continuation_variance"] = meanWithin;
        out["c1_rays"] = c1;
        out["continuation_rays"] = c2;
        out["rays_per_sample"] = cost;
        out["unsplit_variance"] = unsplitV;
        out["unsplit_rays"] = unsplitC;
        out["v1_share_of_unsplit_variance"] = v1 / unsplitV;
        out["c1_share_of_unsplit_rays"] = c1 / unsplitC;
        out["unsplit_v_times_c"] = unsplitV * unsplitC;
        out["v1_times_c1"] = v1 * c1;
        std::cout << out.dump(2) << std::endl;
    } catch (const std::exception& e) {
        std::cerr << "rrs_headroom: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
