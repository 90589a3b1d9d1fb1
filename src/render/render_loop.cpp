#include "render/render_loop.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>

#include "core/rng.h"
#include "render/sample_overhead.h"
#include "rrs/image_statistics.h"
#include "scene/pixel_filter.h"
#include "scene/scene.h"

namespace ears {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

struct TileCounters {
    RenderCounters counters;
    double costSum = 0;
};

const Rgb kDefaultPixelEstimate(0.5f);  // before any estimate exists (the authors' choice)

}  // namespace

int tileEdgeFor(int width, int height, int largest, int workers) {
    int edge = std::max(4, largest);
    const auto tiles = [&](int e) {
        return int64_t((width + e - 1) / e) * int64_t((height + e - 1) / e);
    };
    while (edge > 8 && tiles(edge) < 4 * int64_t(std::max(1, workers)))
        edge = std::max(8, edge / 2);
    return edge;
}

RenderRun renderPasses(const Scene& scene, const Integrator& integrator, Film& film,
                       const RenderBudget& budget, const PassOptions& options,
                       const std::atomic<bool>* cancel, const ProgressCallback& progress) {
    const int width = film.width(), height = film.height();
    const int offsetX = scene.film.cropWidth > 0 ? scene.film.cropX : 0;
    const int offsetY = scene.film.cropHeight > 0 ? scene.film.cropY : 0;
    // The threads that can work: the arena's, within a --threads limit (global_control).
    const int concurrency = int(std::min<size_t>(
        size_t(std::max(1, tbb::this_task_arena::max_concurrency())),
        std::max<size_t>(
            1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))));
    const int tile = tileEdgeFor(width, height, options.tileSize, concurrency);
    const int tilesX = (width + tile - 1) / tile, tilesY = (height + tile - 1) / tile;
    const Camera& camera = scene.camera();
    const PixelFilter filter(scene.film.filter);

    // The pixel estimate is fixed during the passes, so its relative scale is computed once.
    std::vector<Rgb> relativeScales;
    if (options.pixelEstimate) {
        relativeScales.resize(size_t(width) * size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                relativeScales[size_t(y) * size_t(width) + size_t(x)] =
                    relativeErrorScale(options.pixelEstimate->at(x, y), options.relativeError);
    }
    const Rgb defaultScale = relativeErrorScale(kDefaultPixelEstimate, options.relativeError);

    const int tileCount = tilesX * tilesY;
    std::vector<int> tileQueue(static_cast<size_t>(tileCount));
    std::iota(tileQueue.begin(), tileQueue.end(), 0);
    std::vector<double> tileSeconds(static_cast<size_t>(tileCount), 0.0);
    const int workers = std::max(1, std::min(tileCount, concurrency));

    tbb::enumerable_thread_specific<TileCounters> perThread;
    const auto start = Clock::now();
    RenderRun run;
    std::atomic<bool> outOfTime{false};
    // Every render completes at least one pass before its time budget may stop it: a
    // budget shorter than one pass gives a 1-spp image, not a black one.
    bool mayTimeOut = false;

    auto stopRequested = [&]() {
        if (cancel && cancel->load(std::memory_order_relaxed)) return true;
        if (budget.wholePasses || !mayTimeOut) return false;  // time is checked between passes
        if (budget.seconds > 0 && secondsSince(start) >= budget.seconds) {
            outOfTime.store(true, std::memory_order_relaxed);
            return true;
        }
        return outOfTime.load(std::memory_order_relaxed);
    };

    for (int pass = 0; budget.spp <= 0 || pass < budget.spp; ++pass) {
        if (budget.spp <= 0 && budget.seconds <= 0) break;  // no budget: nothing to do
        if (stopRequested()) break;
        if (budget.wholePasses && pass > 0 && budget.seconds > 0 &&
            secondsSince(start) >= budget.seconds)
            break;
        const uint64_t sampleIndex =
            options.firstSampleIndex + uint64_t(pass) * options.sampleStride + options.sampleOffset;
        bool passComplete = true;
        std::atomic<bool> aborted{false};
        // Every worker takes the next tile of the queue until it is empty. A range split
        // by TBB was measured to stay split in two equal halves, one per thread, pass after
        // pass, so the thread with the cheaper half waited a fifth of the time for the
        // other (docs/performance.md, "Tiles from a queue").
        std::atomic<int> nextInQueue{0};
        tbb::parallel_for(0, workers, [&](int) {
            TileCounters& local = perThread.local();
            std::optional<ImageStatistics::Accumulator> errors;
            if (options.statistics) errors.emplace(options.statistics->makeAccumulator());
            std::vector<TimedSample> timed;
            const int timingStride = options.sampleOverhead ? options.sampleOverhead->stride() : 0;
            for (;;) {
                const int queued = nextInQueue.fetch_add(1, std::memory_order_relaxed);
                if (queued >= tileCount) break;
                if (stopRequested()) {
                    aborted.store(true, std::memory_order_relaxed);
                    break;
                }
                const int t = tileQueue[size_t(queued)];
                const auto tileStart = Clock::now();
                const int x0 = (t % tilesX) * tile, y0 = (t / tilesX) * tile;
                const int x1 = std::min(width, x0 + tile), y1 = std::min(height, y0 + tile);
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        const int fx = offsetX + x, fy = offsetY + y;
                        const bool timeThis =
                            timingStride > 0 && (x + y * width + pass) % timingStride == 0;
                        const uint64_t startTicks = timeThis ? cycleCount() : 0;
                        // The random sequence depends only on (seed, pixel, sample index),
                        // never on the thread or the tile order.
                        const uint64_t pixelId =
                            uint64_t(fy) * uint64_t(scene.film.width) + uint64_t(fx);
                        Pcg32 rng = cameraSampleRng(options.seed, pixelId, sampleIndex);
                        CameraSampleInput in;
                        // Filter importance sampling: the offset comes from the filter
                        // and the sample counts, weighted, for this pixel only.
                        const PixelSample fs = filter.samplePixel(fx, fy, rng.next2D());
                        in.ray = camera.generateRay(fs.filmPosition);
                        in.wantAuxiliary = options.auxiliary;
                        in.recordFactors = options.recordFactors;
                        const Rgb estimate = options.pixelEstimate ? options.pixelEstimate->at(x, y)
                                                                   : kDefaultPixelEstimate;
                        const Rgb scale =
                            options.pixelEstimate
                                ? relativeScales[size_t(y) * size_t(width) + size_t(x)]
                                : defaultScale;
                        if (options.pixelEstimate || options.statistics) in.relativeScale = scale;
                        CameraSampleResult s = integrator.sample(in, rng, local.counters);
                        s.radiance *= fs.weight;
                        film.addSample(x, y, s.radiance);
                        if (options.auxiliary) film.addAuxiliary(x, y, s.albedo, s.normal);
                        if (options.recordFactors) film.addFactors(x, y, s.factors);
                        if (errors) errors->add(s.radiance, estimate, scale, s.cost);
                        local.costSum += s.cost;
                        if (s.cost > local.counters.maxSampleCost)
                            local.counters.maxSampleCost = s.cost;
                        if (timeThis)
                            timed.push_back({float(s.cost), float(cycleCount() - startTicks)});
                    }
                tileSeconds[size_t(t)] = secondsSince(tileStart);
            }
            if (errors) options.statistics->merge(*errors);
            if (!timed.empty()) options.sampleOverhead->merge(timed);
        });
        if (options.statistics) options.statistics->endPass();
        // Longest tiles first in the next pass (they cost about what they cost in this one),
        // so that the pass does not end waiting for one expensive tile taken last.
        std::stable_sort(tileQueue.begin(), tileQueue.end(), [&](int a, int b) {
            return tileSeconds[size_t(a)] > tileSeconds[size_t(b)];
        });
        if (aborted.load()) passComplete = false;
        if (passComplete) run.passes++;
        if (run.passes > 0) mayTimeOut = true;
        if (progress) {
            PassProgress p;
            p.passesDone = run.passes;
            p.passesPlanned = budget.spp;
            p.seconds = secondsSince(start);
            p.budgetSeconds = budget.seconds;
            progress(p);
        }
        if (!passComplete) break;
    }
    run.seconds = secondsSince(start);
    run.interrupted = cancel && cancel->load();
    for (const TileCounters& c : perThread) {
        run.counters += c.counters;
        run.costSum += c.costSum;
    }
    return run;
}

}  // namespace ears
