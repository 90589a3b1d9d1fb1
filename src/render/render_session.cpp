#include "render/render_session.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "media/medium.h"
#include "media/phase_function.h"
#include "render/cost_calibration.h"
#include "render/distributed_render.h"
#include "render/integrator.h"
#include "render/progress_bar.h"
#include "render/sample_overhead.h"
#include "rrs/direction_bins.h"
#include "rrs/per_kind_policy.h"
#include "rrs/policy.h"
#include "rrs/policy_factory.h"
#include "rrs/statistics_cache.h"
#include "scene/scene.h"

namespace ears {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

RrsParams rrsParamsFor(const Scene& scene, const SessionOptions& options) {
    const IntegratorSettings& is = scene.integrator;
    RrsParams p;
    p.rrDepth = options.rrDepth.value_or(is.rrDepth);
    p.splittingMin = options.splittingMin.value_or(is.splittingMin);
    p.splittingMax = options.splittingMax.value_or(is.splittingMax);
    p.outlierRejection = double(options.outlierRejection.value_or(is.outlierRejection));
    if (p.outlierRejection < 0) {
        // The paper drops 0.001 % of the pixels per pass; the authors' fixed 10 is that at
        // 1 Mpx. A fixed count would distort V on small images.
        const double pixels = double(scene.film.regionWidth()) * scene.film.regionHeight();
        // Kept fractional: below 100,000 pixels it drops one sample every few passes
        // rather than none (ImageStatistics), so V of a small image is not ruled by its
        // few brightest samples.
        p.outlierRejection = 1e-5 * pixels;
    }
    if (options.memoryCapMiB) p.memoryCapBytes = size_t(*options.memoryCapMiB * 1024.0 * 1024.0);
    if (options.cacheHistory) p.cacheHistoryWeight = *options.cacheHistory;
    if (options.withinVertexVariance) p.withinVertexVariance = *options.withinVertexVariance;
    if (options.splitRoundingModelled)
        p.splitRounding =
            *options.splitRoundingModelled ? SplitRounding::Modelled : SplitRounding::Ignored;
    if (options.imageFactorScale) {
        const double s = *options.imageFactorScale;
        if (!(std::isfinite(s) && s > 0))
            throw InputError("--image-factor-scale: expected a finite number > 0, got " +
                             std::to_string(s));
        p.imageFactorScale = s;
    }
    if (options.earsStartDepth) {
        if (*options.earsStartDepth < 1)
            throw InputError("--ears-start-depth: expected a depth >= 1, got " +
                             std::to_string(*options.earsStartDepth));
        p.earsStartDepth = *options.earsStartDepth;
    }
    if (options.earsMinSamples) p.minDecisionSamples = *options.earsMinSamples;
    if (options.adaptiveMediumPooling) p.adaptiveMediumPooling = *options.adaptiveMediumPooling;
    if (options.cacheUsableThreshold) p.usableThreshold = *options.cacheUsableThreshold;
    if (options.cacheSplitThreshold) p.splitThreshold = *options.cacheSplitThreshold;
    if (options.cacheEarlyUse) p.earlyUseMinSamples = *options.cacheEarlyUse;
    p.sceneBounds = scene.bounds();
    p.mediaBounds = scene.mediaBounds();
    // Invalid exactly when no medium is ever entered: no medium vertex can occur.
    p.mediumVertices = p.mediaBounds.valid();
    if (!(p.splittingMin > 0) || !(p.splittingMax >= 1) || p.splittingMin > 1) {
        // Say where the failing limits came from: the command line, or the scene's line.
        const bool fromScene =
            (!options.splittingMin || !options.splittingMax) && !is.splittingLocation.empty();
        throw InputError((fromScene ? is.splittingLocation + ": splittingMin, splittingMax"
                                    : std::string("--splitting-min, --splitting-max")) +
                         ": expected 0 < min <= 1 <= max, got " + std::to_string(p.splittingMin) +
                         ", " + std::to_string(p.splittingMax));
    }
    return p;
}

nlohmann::json iterationsJson(const std::vector<IterationRecord>& iterations) {
    nlohmann::json arr = nlohmann::json::array();
    for (const IterationRecord& r : iterations)
        arr.push_back({{"index", r.index},
                       {"spp", r.spp},
                       {"seconds", r.seconds},
                       {"cost", r.cost},
                       {"sample_overhead", r.sampleOverhead},
                       {"relative_variance", r.variance},
                       {"efficiency", r.efficiency},
                       {"image_factor", r.imageFactor},
                       {"variance_relative_error", r.varianceRelativeError},
                       {"factor_used", r.factorUsed},
                       {"next_factor", r.nextFactor},
                       {"factor_rejected", r.factorRejected},
                       {"merge_weight", r.mergeWeight},
                       {"pretraining", r.pretraining},
                       {"outliers_rejected", r.rejected}});
    return arr;
}

// Per iteration of a render on several processes: the cache's hash (equal on all) and
// what the iteration exchanged.
void addIterationCommunication(nlohmann::json& arr,
                               const std::vector<IterationRecord>& iterations) {
    for (size_t i = 0; i < iterations.size() && i < arr.size(); ++i) {
        char hash[17];
        std::snprintf(hash, sizeof hash, "%016llx", (unsigned long long)iterations[i].cacheHash);
        arr[i]["cache_hash"] = hash;
        arr[i]["communication_bytes"] = iterations[i].communicationBytes;
        arr[i]["communication_seconds"] = iterations[i].communicationSeconds;
    }
}

}  // namespace

std::string sessionRrsName(const SessionOptions& options, const std::string& sceneDefault) {
    const std::string both = options.rrs.value_or(sceneDefault);
    if (!options.rrsSurface && !options.rrsMedium) return both;
    // A pair given as the common method is split first, so that --rrs a/b --rrs-medium c
    // means a/c.
    const size_t slash = both.find('/');
    const std::string surface = slash == std::string::npos ? both : both.substr(0, slash);
    const std::string medium = slash == std::string::npos ? both : both.substr(slash + 1);
    return options.rrsSurface.value_or(surface) + "/" + options.rrsMedium.value_or(medium);
}

std::string rrsNamesHelp() {
    std::string s;
    for (const std::string& n : rrsPolicyNames()) s += (s.empty() ? "" : ", ") + n;
    return s + " (also the EARS authors' names noRR, classicRR, ADRR, ADRRS, EAR, EARS)";
}

std::string iterationTable(const std::vector<IterationRecord>& iterations) {
    std::ostringstream s;
    char line[200];
    std::snprintf(line, sizeof line, "%4s %5s %8s %10s %12s %12s %8s %8s %8s %8s %s\n", "iter",
                  "spp", "seconds", "cost", "rel.var", "efficiency", "used", "sqrt(C/V)", "next",
                  "weight", "");
    s << line;
    for (const IterationRecord& r : iterations) {
        std::snprintf(line, sizeof line,
                      "%4d %5d %8.2f %10.3f %12.5g %12.5g %8.4g %8.4g %8.4g %8.3f %s\n", r.index,
                      r.spp, r.seconds, r.cost, r.variance, r.efficiency, r.factorUsed,
                      r.imageFactor, r.nextFactor, r.mergeWeight,
                      r.pretraining      ? "(pre-training, classic RR)"
                      : r.factorRejected ? "(less efficient than the best: back to its factor)"
                                         : "");
        s << line;
    }
    return s.str();
}

void checkSessionOptions(const Scene& scene, const SessionOptions& options) {
    const IntegratorSettings& is = scene.integrator;
    // Unless the command line replaces it (--rrs, or both per-kind methods).
    if (!options.rrs && !(options.rrsSurface && options.rrsMedium) &&
        !is.rrsStrategyLocation.empty()) {
        // The scene's own method: its error names the scene file and line.
        try {
            (void)canonicalRrsName(is.rrsStrategy);
        } catch (const InputError& e) {
            throw InputError(is.rrsStrategyLocation + ": rrsStrategy: " + e.what());
        }
    }
    (void)canonicalRrsName(sessionRrsName(options, is.rrsStrategy));
    (void)rrsParamsFor(scene, options);
    if (options.lightSampling) (void)parseLightSampling(*options.lightSampling);
    if (options.cost) (void)parseCostMode(*options.cost);
    if (options.factorControl) (void)parseFactorControl(*options.factorControl);
    if (options.relativeError) (void)parseRelativeError(*options.relativeError);
    if (options.mediumBins) {
        const int bins = *options.mediumBins;
        if (bins != 1 && bins != 4 && bins != 16)
            throw InputError("--medium-bins: expected 1, 4 or 16, got " + std::to_string(bins));
    }
    const std::string requested = lower(options.integrator.value_or(is.type));
    if (requested != "path" && requested != "volpath" && requested != "volpathmis" &&
        requested != "recursive_path")
        throw InputError("unknown integrator '" + requested +
                         "' (expected path, volpath, volpathmis or recursive_path)");
    if (options.spp && *options.spp < 0) throw InputError("--spp must be positive");
    if (options.seconds && *options.seconds < 0) throw InputError("--time must be positive");
}

namespace {
// The surface maps, and the medium maps when the scene has media.
std::vector<FactorMap> factorMapsOf(const Film& film, bool media) {
    std::vector<FactorMap> maps;
    for (const VertexKind kind : {VertexKind::Surface, VertexKind::Medium}) {
        if (kind == VertexKind::Medium && !media) continue;
        for (int d = 1; d <= DepthFactorSums::kDepths; ++d)
            maps.push_back({kind, d, film.factorMap(kind, d)});
    }
    return maps;
}
}  // namespace

SessionResult runRenderSession(const Scene& scene, const SessionOptions& options,
                               const std::atomic<bool>* cancel) {
    checkSessionOptions(scene, options);
    const IntegratorSettings& is = scene.integrator;
    const ProcessGroup& group = options.group ? *options.group : singleProcess();
    const std::string rrsName = sessionRrsName(options, is.rrsStrategy);
    const RrsParams params = rrsParamsFor(scene, options);
    std::unique_ptr<RrsPolicy> policy = createRrsPolicy(rrsName, params);
    // Sharing may rebuild the cache's initial tree for more threads, so the warning below
    // reads the tree every process starts from (renderLearning's own call then does nothing).
    if (group.distributed()) policy->shareStatistics(&group);
    if (const StatisticsCache* cache = policy->statisticsCache();
        cache && cache->params().presplitDepth < cache->requestedPresplitDepth())
        logWarning("--memory-cap of " + std::to_string(cache->params().memoryCapBytes >> 10) +
                   " KiB holds " + std::to_string(cache->params().presplitDepth) + " of the " +
                   std::to_string(cache->requestedPresplitDepth()) +
                   " levels of the statistics cache's initial grid; it starts coarser");

    PathSettings ps;
    ps.maxDepth = options.maxDepth.value_or(is.maxDepth);
    ps.hideEmitters = is.hideEmitters;
    ps.strictNormals = is.strictNormals;
    if (options.lightSampling) ps.lightSampling = parseLightSampling(*options.lightSampling);
    // The work cost model is measured on this machine and scene before rendering; only the
    // learning methods read costs, and only media add work to the rays.
    std::optional<CostCalibration> calibration;
    const CostMode costMode = options.cost ? parseCostMode(*options.cost) : CostMode::Rays;
    if (costMode != CostMode::Rays) {
        calibration = calibrateWorkCost(scene);
        ps.costModel = calibration->model;
        ps.costModel.mode = costMode;
        // Every process decides with rank 0's weights: one cost model for one image.
        double weights[] = {ps.costModel.perLookup, ps.costModel.perSegment};
        group.broadcast(weights);
        ps.costModel.perLookup = weights[0];
        ps.costModel.perSegment = weights[1];
    }
    if (options.mediumBins) {
        const int bins = *options.mediumBins;  // 1, 4 or 16 (checkSessionOptions)
        ps.mediumDirectionResolution = bins == 1 ? 1 : bins == 4 ? 2 : 4;
    }
    // A scene without media never runs medium code: the surface integrator serves it even
    // when the file asks for volpath. Media force the volumetric integrator, whatever the
    // file says (a surface integrator would silently ignore them).
    std::unique_ptr<Integrator> integrator = scene.hasMedia() || options.forceVolumetricIntegrator
                                                 ? makeVolPathIntegrator(scene, *policy, ps)
                                                 : makePathIntegrator(scene, *policy, ps);

    // Budget: the command line wins; else the scene's recursive_path `budget` (seconds);
    // else the scene's sample count.
    RenderBudget budget;
    if (options.seconds) budget.seconds = *options.seconds;
    if (options.spp) budget.spp = *options.spp;
    if (!options.seconds && !options.spp) {
        if (is.budgetSeconds > 0)
            budget.seconds = is.budgetSeconds;
        else
            budget.spp = scene.sampler.sampleCount;
    }

    SessionResult result;
    const int width = scene.film.regionWidth(), height = scene.film.regionHeight();
    PassOptions pass;
    const uint64_t seed = options.seed.value_or(scene.sampler.seed);
    pass.seed = seed;
    pass.recordFactors = options.factorMaps;
    pass.auxiliary = options.auxiliary;
    ProgressBar bar;
    ProgressCallback progress;
    if (options.progress) progress = [&bar](const PassProgress& p) { bar.update(p); };

    ReportContext ctx;
    ctx.sceneFile = scene.sourceFile;
    ctx.integrator = integrator->name();
    ctx.rrs = policy->name();
    if (const auto* pair = dynamic_cast<const PerKindPolicy*>(policy.get())) {
        ctx.rrsSurface = pair->surface().name();
        ctx.rrsMedium = pair->medium().name();
    } else {
        ctx.rrsSurface = ctx.rrsMedium = policy->name();
    }
    ctx.lightSampling = lightSamplingName(ps.lightSampling);
    ctx.threads = options.threads;
    ctx.seed = seed;

    // The processes start together, so that their time budgets end together.
    if (group.distributed()) {
        double start[] = {0.0};
        group.sum(start);
    }
    if (policy->learns()) {
        LearningBudget lb;
        lb.spp = budget.spp;
        lb.seconds = budget.seconds;  // with both, the render stops at whichever comes first
        if (options.minIterationSamples) lb.minIterationSamples = *options.minIterationSamples;
        const FactorControl control = options.factorControl
                                          ? parseFactorControl(*options.factorControl)
                                          : FactorControl::Guarded;
        // `--cost time`: the fixed cost of a camera sample, timed while rendering.
        std::optional<SampleOverheadMeter> overhead;
        PassOptions learningPass = pass;
        learningPass.relativeError = options.relativeError
                                         ? parseRelativeError(*options.relativeError)
                                         : RelativeError::Relmse;
        if (costMode == CostMode::Time) learningPass.sampleOverhead = &overhead.emplace();
        LearningResult lr =
            renderLearning(scene, *integrator, *policy, lb, learningPass, params.outlierRejection,
                           cancel, progress, control, options.checkpoints, group);
        bar.finish();
        result.run = pooledRun(lr.run, group);
        result.iterations = lr.iterations;
        result.images.color = std::move(lr.merged);
        if (options.auxiliary) {
            result.images.albedo = std::move(lr.albedo);
            result.images.normal = std::move(lr.normal);
        }
        if (options.varianceLayer)
            logWarning(
                "--variance is not written for learning methods: their image is a "
                "weighted merge of iterations, not a mean of equal samples");
        if (options.factorMaps && lr.factorFilm)
            result.images.factorMaps = factorMapsOf(*lr.factorFilm, scene.hasMedia());
        const double spp = lr.totalSpp;
        result.stats = renderStatistics(width, height, spp, spp + 1, spp, result.run, ctx);
        result.stats["spp"]["max"] = spp;  // per-pixel counts differ by at most one pass
        result.stats["iterations"] = iterationsJson(result.iterations);
        if (group.distributed()) {
            addIterationCommunication(result.stats["iterations"], result.iterations);
            result.stats["processes"] = processStatistics(lr.run, options.threads, group);
        }
        result.stats["factor_control"] = factorControlName(control);
        result.stats["relative_error"] = relativeErrorName(learningPass.relativeError);
        if (budget.spp > 0) result.stats["min_iteration_samples"] = lb.minIterationSamples;
        if (rrsName.find("ears") != std::string::npos) {
            result.stats["ears_start_depth"] = params.earsStartDepth;
            result.stats["ears_min_decision_samples"] = params.minDecisionSamples;
            result.stats["image_factor_scale"] = params.imageFactorScale;
        }
        nlohmann::json cost = {{"mode", costModeName(ps.costModel.mode)},
                               {"per_lookup", ps.costModel.perLookup},
                               {"per_segment", ps.costModel.perSegment}};
        if (calibration) {
            cost["ray_ns"] = calibration->raySeconds * 1e9;
            cost["lookup_ns"] = calibration->lookupSeconds * 1e9;
            cost["segment_ns"] = calibration->segmentSeconds * 1e9;
        }
        result.stats["cost_model"] = cost;
        if (const StatisticsCache* cache = policy->statisticsCache()) {
            result.stats["cache"] = {{"memory_bytes", cache->memoryBytes()},
                                     {"memory_cap_bytes", cache->params().memoryCapBytes},
                                     {"presplit_depth", cache->params().presplitDepth},
                                     {"nodes", cache->nodeCount()},
                                     {"surface_leaves", cache->leafCount(VertexKind::Surface)},
                                     {"medium_leaves", cache->leafCount(VertexKind::Medium)}};
            const Bounds3& mb = cache->rootBounds(VertexKind::Medium);
            result.stats["cache"]["usable_samples"] = cache->params().usableThreshold;
            result.stats["cache"]["early_use_min_samples"] = cache->params().earlyUseMinSamples;
            result.stats["cache"]["medium_root_bounds"] = {{mb.lo.x, mb.lo.y, mb.lo.z},
                                                           {mb.hi.x, mb.hi.y, mb.hi.z}};
            // The direction bins of each medium's vertices (rrs/direction_bins.h).
            nlohmann::json bins = nlohmann::json::array();
            for (const auto& medium : scene.media) {
                const int r = ps.mediumDirectionResolution > 0
                                  ? ps.mediumDirectionResolution
                                  : directionResolutionForPhase(medium->phase().anisotropy());
                bins.push_back({{"phase", medium->phase().name()},
                                {"mean_cosine", medium->phase().meanCosine()},
                                {"direction_bins", r * r}});
            }
            result.stats["cache"]["medium_direction_bins"] = bins;
            result.stats["cache"]["medium_bin_pooling"] =
                cache->params().adaptiveMediumPooling ? "adaptive" : "off";
            result.stats["cache"]["pooled_medium_bin_fraction"] = cache->pooledMediumBinFraction();
            // How EARS-RRS' splitting factor was made (--split-variance, --split-rounding); no
            // other method has a splitting factor that reads a variance.
            if (policy->name().find("ears-rrs") != std::string::npos) {
                result.stats["split_variance"] =
                    cache->params().withinVertexVariance ? "within" : "bin";
                result.stats["split_rounding"] =
                    params.splitRounding == SplitRounding::Modelled ? "model" : "ignore";
            }
        }
    } else {
        result.film = std::make_unique<Film>(width, height, options.auxiliary);
        if (options.factorMaps) result.film->enableFactorMaps();
        CheckpointSchedule schedule(options.checkpoints);
        ProgressCallback plainProgress = progress;
        if (options.checkpoints.active())
            plainProgress = [&](const PassProgress& p) {
                const std::vector<double> due = schedule.due(p.seconds);
                if (!due.empty()) {
                    const Image image = result.film->mean();
                    for (double target : due)
                        options.checkpoints.callback(
                            Checkpoint{target, p.seconds, p.passesDone, image});
                }
                if (progress) progress(p);
            };
        // Each process renders its share of the passes (all of them until the time budget).
        RenderBudget share = budget;
        if (budget.spp > 0) share.spp = passShare(budget.spp, group.rank(), group.size());
        interleaveSamples(pass, group);
        RenderRun local;
        if (group.distributed() && options.checkpoints.active())
            local = renderPassRounds(scene, *integrator, *result.film, budget, pass, cancel,
                                     progress, options.checkpoints, group);
        else if (!(share.spp == 0 && budget.spp > 0))
            local =
                renderPasses(scene, *integrator, *result.film, share, pass, cancel, plainProgress);
        bar.finish();
        // A process whose share was done before a cancel still reports it.
        if (cancel && cancel->load()) local.interrupted = true;
        result.film->sumOver(group);
        result.run = pooledRun(local, group);
        const nlohmann::json processes = group.distributed()
                                             ? processStatistics(local, options.threads, group)
                                             : nlohmann::json();
        result.images.color = result.film->mean();
        if (options.auxiliary) {
            result.images.albedo = result.film->albedo();
            result.images.normal = result.film->normal();
        }
        if (options.varianceLayer) result.images.variance = result.film->sampleVariance();
        if (options.factorMaps)
            result.images.factorMaps = factorMapsOf(*result.film, scene.hasMedia());
        result.stats = renderStatistics(*result.film, result.run, ctx);
        if (group.distributed()) result.stats["processes"] = processes;
    }
    if (result.run.counters.nonFiniteSamples > 0)
        logWarning(std::to_string(result.run.counters.nonFiniteSamples) +
                   " camera samples were NaN or infinite and were discarded");
    if (result.run.counters.workBoundHits > 0)
        logWarning(std::to_string(result.run.counters.workBoundHits) +
                   " camera samples reached the per-path work bound in media and were cut short");
    // The output never holds NaN or infinity, whatever produced it (samples are checked one
    // by one, but a merge or a layer could still carry one): such pixels become black,
    // and are counted and reported.
    uint64_t repaired = 0;
    for (Image* image : {&result.images.color, &result.images.albedo, &result.images.normal,
                         &result.images.variance})
        repaired += zeroNonFinite(*image);
    result.stats["non_finite_pixels_repaired"] = repaired;
    // The image's mean (over pixels and channels), for run-to-run studies from the JSON.
    double sum = 0;
    for (const Rgb& p : result.images.color.pixels()) sum += double(p.r) + p.g + p.b;
    const size_t values = 3 * result.images.color.pixels().size();
    result.stats["image_mean"] = values > 0 ? sum / double(values) : 0.0;
    if (repaired > 0)
        logWarning(std::to_string(repaired) +
                   " pixel values of the output were NaN or infinite and were written as 0");
    return result;
}

}  // namespace ears
