#include "render/learning_render.h"

#include <chrono>
#include <cmath>

#include "render/distributed_render.h"
#include "render/sample_overhead.h"
#include "rrs/denoiser.h"
#include "rrs/image_statistics.h"
#include "rrs/policy.h"
#include "rrs/statistics_cache.h"
#include "scene/scene.h"

namespace ears {

std::vector<int> learningSppSchedule(int totalSpp, long long pixels, int processes,
                                     long long minSamples) {
    std::vector<int> sizes;
    const long long unit = std::max(1, processes);
    minSamples = std::max(1LL, minSamples);
    long long minSpp = pixels > 0 ? (minSamples + pixels - 1) / pixels : minSamples;
    // At most 1/kBaseIterationsPerBudget of the budget per base iteration, so that
    // pre-training (3 of them) stays under 5 % of it, as a time budget's first 3 s are of a
    // minute: a small budget gets smaller iterations rather than mostly classic RR.
    minSpp = std::min(minSpp, std::max(1LL, totalSpp / kBaseIterationsPerBudget));
    const long long base = (std::max(minSpp, unit) + unit - 1) / unit * unit;
    const auto sizeOf = [&](int i) { return base << std::min(20, i / 8); };  // < 2^62
    long long remaining = totalSpp;
    for (int i = 0; remaining > 0; ++i) {
        long long size = sizeOf(i);
        // Stretch the last iteration rather than leaving a remainder too small to matter.
        if (remaining - size < sizeOf(i + 1)) size = remaining;
        sizes.push_back(int(std::min(size, remaining)));
        remaining -= sizes.back();
    }
    return sizes;
}

namespace {

using Clock = std::chrono::steady_clock;

// Largest share of a time-budget render that denoising the pixel estimate may take.
constexpr double kDenoiseTimeShare = 0.01;
// Samples per pixel of albedo and normal the denoiser needs: features are nearly noise
// free (one bounce, no lighting), so further pre-training iterations skip them unless the
// user asked for the layers (PassOptions::auxiliary). A time budget's first iteration
// usually has more than this already.
constexpr double kDenoiserAuxiliarySpp = 16;

// Adds `from` (weight wFrom) into `into` (weight wInto) pixel by pixel.
void blendInto(Image& into, double wInto, const Image& from, double wFrom) {
    if (into.empty()) {
        into = from;
        return;
    }
    const double total = wInto + wFrom;
    if (!(total > 0)) return;
    for (size_t i = 0; i < into.pixels().size(); ++i)
        into.pixels()[i] =
            into.pixels()[i] * float(wInto / total) + from.pixels()[i] * float(wFrom / total);
}

}  // namespace

LearningResult renderLearning(const Scene& scene, const Integrator& integrator, RrsPolicy& policy,
                              const LearningBudget& budget, const PassOptions& baseOptions,
                              double outlierRejection, const std::atomic<bool>* cancel,
                              const ProgressCallback& progress, FactorControl factorControl,
                              const CheckpointRequest& checkpoints, const ProcessGroup& group) {
    LearningResult result;
    const bool distributed = group.distributed();
    if (distributed) policy.shareStatistics(&group);
    const int width = scene.film.regionWidth(), height = scene.film.regionHeight();
    ImageStatistics statistics(outlierRejection);
    IterationMerger merger(true);
    CheckpointSchedule schedule(checkpoints);
    ImageFactorControl control(factorControl);
    double factorInUse = 1.0;  // what the policies start with
    // The pixel estimate starts at a constant 0.5 (no information yet).
    Image pixelEstimate(width, height);
    for (auto& p : pixelEstimate.pixels()) p = Rgb(0.5f);
    double auxiliarySpp = 0;
    int sppAtLastEstimate = 0;
    double denoiseSeconds = 0;

    const std::vector<int> sppSchedule =
        budget.spp > 0 ? learningSppSchedule(budget.spp, (long long)width * height, group.size(),
                                             budget.minIterationSamples)
                       : std::vector<int>{};
    const auto start = Clock::now();
    uint64_t sampleIndex = baseOptions.firstSampleIndex;
    for (int iteration = 0;; ++iteration) {
        // The plan of this iteration: rank 0's, on every process.
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        RenderBudget iterationBudget;
        iterationBudget.wholePasses = true;
        bool stop = false, lastIteration = false;
        if (budget.spp > 0) {
            if (iteration >= int(sppSchedule.size()) ||
                (budget.seconds > 0 && elapsed >= budget.seconds)) {
                stop = true;
            } else {
                iterationBudget.spp = sppSchedule[size_t(iteration)];
                if (budget.seconds > 0) iterationBudget.seconds = budget.seconds - elapsed;
                lastIteration = iteration + 1 == int(sppSchedule.size());
            }
        } else {
            const double left = budget.seconds - elapsed;
            if (left <= 0.01) {
                stop = true;
            } else {
                double length =
                    budget.firstIterationSeconds * double(1 << std::min(20, iteration / 8));
                const double nextLength =
                    budget.firstIterationSeconds * double(1 << std::min(20, (iteration + 1) / 8));
                if (left - length < nextLength) length = left;  // the last one ends at the budget
                iterationBudget.seconds = std::min(length, left);
                lastIteration = iterationBudget.seconds >= left - 1e-9;
            }
        }
        bool cancelled = cancel && cancel->load();
        const CommunicationTotals commBefore = group.communication();
        if (distributed) {
            double plan[] = {stop ? 1.0 : 0.0, double(iterationBudget.spp), iterationBudget.seconds,
                             lastIteration ? 1.0 : 0.0};
            group.broadcast(plan);
            stop = plan[0] > 0;
            iterationBudget.spp = int(plan[1]);
            iterationBudget.seconds = plan[2];
            lastIteration = plan[3] > 0;
            double anyCancel[] = {cancelled ? 1.0 : 0.0};
            group.maximum(anyCancel);
            cancelled = anyCancel[0] > 0;
        }
        if (stop || cancelled) break;
        // This process's passes of the iteration; with an spp budget a process may have none.
        const int globalSpp = iterationBudget.spp;
        iterationBudget.spp = passShare(globalSpp, group.rank(), group.size());
        const bool nothingToRender = globalSpp > 0 && iterationBudget.spp == 0;

        policy.beginIteration(iteration);
        statistics.beginIteration();
        const bool auxiliary =
            policy.pretraining() && (baseOptions.auxiliary || auxiliarySpp < kDenoiserAuxiliarySpp);
        Film film(width, height, auxiliary, /*variance=*/false);
        if (baseOptions.recordFactors && lastIteration) film.enableFactorMaps();
        PassOptions options = baseOptions;
        options.statistics = &statistics;
        options.pixelEstimate = &pixelEstimate;
        options.firstSampleIndex = sampleIndex;
        interleaveSamples(options, group);
        options.auxiliary = auxiliary;
        options.recordFactors = baseOptions.recordFactors && lastIteration;
        const auto iterationStart = Clock::now();
        // Progress over the whole render, not the iteration.
        const int sppBefore = result.totalSpp;
        ProgressCallback overall;
        if (progress || checkpoints.active())
            overall = [&](const PassProgress& p) {
                const double now = std::chrono::duration<double>(Clock::now() - start).count();
                // (on several processes checkpoints wait for the iteration's end, below)
                const std::vector<double> due =
                    distributed ? std::vector<double>{} : schedule.due(now);
                if (!due.empty() && checkpoints.active()) {
                    // What an interrupt now would write: the merged iterations so far and
                    // this iteration's complete passes, weighted as the merger would.
                    IterationMerger sofar = merger;
                    if (p.passesDone > 0)
                        // (its V is not measured yet: NaN keeps it out of the pool)
                        sofar.add(film.mean(), p.passesDone, NAN, policy.pretraining());
                    const Image image = sofar.merged();
                    for (double target : due)
                        checkpoints.callback(
                            Checkpoint{target, now, sppBefore + p.passesDone, image});
                }
                if (!progress) return;
                PassProgress g;
                // (on several processes: rank 0's passes stand for every process's)
                g.passesDone = sppBefore + p.passesDone * group.size();
                g.passesPlanned = budget.spp;
                g.seconds = std::chrono::duration<double>(Clock::now() - start).count();
                g.budgetSeconds = budget.seconds;
                progress(g);
            };
        const RenderRun run =
            nothingToRender
                ? RenderRun{}
                : renderPasses(scene, integrator, film, iterationBudget, options, cancel, overall);
        result.run.counters += run.counters;
        result.run.costSum += run.costSum;
        result.run.passes += run.passes;
        result.run.interrupted = run.interrupted;
        // What every process rendered: the passes (sum, and the most any one rendered, which
        // the next iteration's sample numbering starts after), samples and interrupts.
        int passes = run.passes, mostPasses = run.passes;
        uint64_t cameraSamples = run.counters.cameraSamples;
        bool interrupted = run.interrupted;
        if (distributed) {
            double sums[] = {double(run.passes), double(run.counters.cameraSamples)};
            group.sum(sums);
            double maxima[] = {double(run.passes), run.interrupted ? 1.0 : 0.0};
            group.maximum(maxima);
            passes = int(sums[0]);
            cameraSamples = uint64_t(sums[1]);
            mostPasses = int(maxima[0]);
            interrupted = maxima[1] > 0;
            film.sumOver(group);
        }
        sampleIndex += (uint64_t(mostPasses) + 1) * uint64_t(group.size());
        if (passes == 0 && cameraSamples == 0) break;

        const double sampleOverhead =
            baseOptions.sampleOverhead ? baseOptions.sampleOverhead->endIteration(group) : 0.0;
        const IterationEstimate estimate = statistics.endIteration(group, sampleOverhead);
        IterationRecord record;
        record.index = iteration;
        record.spp = passes;
        record.seconds = std::chrono::duration<double>(Clock::now() - iterationStart).count();
        record.cost = estimate.cost;
        record.sampleOverhead = estimate.sampleOverhead;
        record.variance = estimate.variance;
        record.efficiency =
            estimate.cost * estimate.variance > 0 ? 1.0 / (estimate.cost * estimate.variance) : 0.0;
        record.imageFactor = estimate.imageFactor;
        record.varianceRelativeError = estimate.varianceRelativeError;
        record.pretraining = policy.pretraining();
        record.rejected = estimate.rejected;
        record.factorUsed = factorInUse;
        const FactorDecision decision = control.update(estimate, factorInUse, record.pretraining);
        record.nextFactor = decision.next;
        record.factorRejected = decision.rejected;
        factorInUse = decision.next;
        result.iterations.push_back(record);

        // An interrupted iteration has pixels with one sample more than others; its mean
        // image is still unbiased per pixel. Its spp for weighting is the passes completed
        // (at least one, so a single interrupted pass is not dropped).
        const Image mean = film.mean();
        merger.add(mean, std::max(1, passes), estimate.variance, record.pretraining,
                   estimate.varianceRelativeError);
        result.totalSpp += passes;
        if (film.hasAuxiliary()) {
            blendInto(result.albedo, auxiliarySpp, film.albedo(), passes);
            blendInto(result.normal, auxiliarySpp, film.normal(), passes);
            auxiliarySpp += passes;
        }
        if (film.hasFactorMaps()) {
            result.factorFilm = std::make_unique<Film>(std::move(film));
        }
        policy.endIteration(factorInUse);
        if (distributed) {
            if (const StatisticsCache* cache = policy.statisticsCache())
                result.iterations.back().cacheHash = cache->contentHash();
            const CommunicationTotals commAfter = group.communication();
            result.iterations.back().communicationBytes = commAfter.bytes - commBefore.bytes;
            result.iterations.back().communicationSeconds = commAfter.seconds - commBefore.seconds;
        }
        // On several processes a checkpoint is the merged image at the end of the iteration
        // that crossed its time on rank 0's clock: only there do all hold the same image.
        if (distributed && checkpoints.active()) {
            double now[] = {std::chrono::duration<double>(Clock::now() - start).count()};
            group.broadcast(now);
            const std::vector<double> due = schedule.due(now[0]);
            if (!due.empty()) {
                const Image image = merger.merged();
                for (double target : due)
                    checkpoints.callback(Checkpoint{target, now[0], result.totalSpp, image});
            }
        }
        if (interrupted) break;
        // The next iteration's pixel estimate: the denoised merged image. Denoising costs
        // about as much as a 1-spp pass at high resolution, so it runs whenever the merged
        // image has doubled its samples since the last estimate (log2 of the spp in all),
        // not after every iteration: a coarse surrogate is all the fixed point needs.
        // With a time budget it also waits while denoising has taken more than 1 % of the
        // render so far (checked before each denoise, so one may overshoot); spp budgets
        // keep the deterministic doubling rule alone, so their images depend only on the
        // seed.
        // Growth by 8x denoises regardless, so a slow first denoise cannot freeze the
        // estimate for long. Nothing reads the estimate after the last iteration.
        if (lastIteration) break;
        const double renderSeconds = std::chrono::duration<double>(Clock::now() - start).count();
        const bool withinBudget = budget.spp > 0 ||
                                  denoiseSeconds <= kDenoiseTimeShare * renderSeconds ||
                                  result.totalSpp >= 8 * sppAtLastEstimate;
        bool denoiseNow =
            sppAtLastEstimate == 0 || (result.totalSpp >= 2 * sppAtLastEstimate && withinBudget);
        if (distributed) {  // rank 0's clock decides, so every process keeps the same estimate
            double denoiseVote[] = {denoiseNow ? 1.0 : 0.0};
            group.broadcast(denoiseVote);
            denoiseNow = denoiseVote[0] > 0;
        }
        if (denoiseNow) {
            const auto denoiseStart = Clock::now();
            pixelEstimate = denoise(merger.merged(), result.albedo, result.normal, Image());
            denoiseSeconds += std::chrono::duration<double>(Clock::now() - denoiseStart).count();
            sppAtLastEstimate = result.totalSpp;
        }
    }
    result.merged = merger.merged();
    if (result.merged.empty()) result.merged = Image(width, height);
    const std::vector<double> weights = merger.weights();
    for (size_t i = 0; i < result.iterations.size() && i < weights.size(); ++i)
        result.iterations[i].mergeWeight = weights[i];
    result.run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

}  // namespace ears
