// The `ears` command line: render a Mitsuba scene (the default command), produce a
// reference, or compare RRS methods against a reference.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "core/output_files.h"
#include "core/process_group.h"
#include "media/procedural_cloud.h"
#include "media/vdb_grid.h"
#include "render/method_comparison.h"
#include "render/render_report.h"
#include "render/render_session.h"
#include "rrs/policy_factory.h"
#include "scene/loader.h"
#include "scene/scene.h"
#ifdef EARS_MPI
#include "mpi/mpi_process_group.h"
#endif

namespace {

std::atomic<bool> gCancel{false};

// When the first interrupt arrived (CLOCK_MONOTONIC nanoseconds).
std::atomic<int64_t> gFirstInterruptNs{0};
static_assert(std::atomic<int64_t>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void onInterrupt(int signal) {
    // The first signal finishes the tiles in flight and writes the image. A second Ctrl-C
    // quits at once, but only a SIGINT at least half a second after the first: `timeout`,
    // batch schedulers and `mpirun` send one request to the process and then to its process
    // group, so it arrives twice, and it must still write the image.
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
    const int64_t ns = int64_t(now.tv_sec) * 1000000000 + int64_t(now.tv_nsec);
    int64_t first = 0;
    if (gFirstInterruptNs.compare_exchange_strong(first, ns)) {
        gCancel.store(true);
        return;
    }
    if (signal == SIGINT && ns - first >= 500000000) std::_Exit(130);
}

std::map<std::string, std::string> parseDefines(const std::vector<std::string>& defines) {
    std::map<std::string, std::string> out;
    for (const std::string& d : defines) {
        const size_t eq = d.find('=');
        if (eq == std::string::npos || eq == 0)
            throw ears::InputError("-D expects name=value, got '" + d + "'");
        out[d.substr(0, eq)] = d.substr(eq + 1);
    }
    return out;
}

// Any text but the empty one (which would otherwise read as "not given").
CLI::Validator nonEmpty(const std::string& words) {
    return CLI::Validator(
        [words](const std::string& v) {
            return v.empty() ? "expected " + words + ", got an empty value" : std::string();
        },
        words);
}

// A number in [lo, hi] (NaN and infinities fail: CLI11's Range lets NaN through), with
// the range said in words rather than CLI11's 309-digit bounds.
CLI::Validator finiteIn(double lo, double hi, const std::string& words) {
    return CLI::Validator(
        [lo, hi, words](const std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x) || x < lo || x > hi)
                return "expected " + words + ", got '" + v + "'";
            return std::string();
        },
        words);
}

// A whole number in [lo, hi], said in words.
CLI::Validator integerIn(long long lo, long long hi, const std::string& words) {
    return CLI::Validator(
        [lo, hi, words](const std::string& v) {
            size_t used = 0;
            long long x = 0;
            try {
                x = std::stoll(v, &used);
            } catch (...) {
                used = 0;
            }
            if (v.empty() || used != v.size() || x < lo || x > hi)
                return "expected " + words + ", got '" + v + "'";
            return std::string();
        },
        words);
}

// A 64-bit unsigned seed: digits only (stoull would wrap "-1" around).
CLI::Validator unsignedSeed() {
    return CLI::Validator(
        [](const std::string& v) {
            bool ok = !v.empty() && v.size() <= 20 &&
                      v.find_first_not_of("0123456789") == std::string::npos;
            if (ok) {
                try {
                    (void)std::stoull(v);
                } catch (...) {
                    ok = false;
                }
            }
            return ok ? std::string()
                      : "expected a whole number from 0 to 2^64 - 1, got '" + v + "'";
        },
        "0..2^64-1");
}

// Deepest path a user may ask for by number; -1 asks for unlimited depth.
constexpr long long kMaxFiniteDepth = 1 << 16;

// Options shared by every command that renders.
struct CommonOptions {
    std::string sceneFile;
    std::vector<std::string> defines;
    int spp = 0;
    double seconds = 0;
    std::string rrs, rrsSurface, rrsMedium, integrator;
    int rrDepth = -1, maxDepth = -2, threads = 0, outlierRejection = -1;
    float splittingMin = 0, splittingMax = 0;
    double memoryCapMiB = 0;
    double cacheHistory = -1;
    std::string splitVariance;
    std::string splitRounding;
    double imageFactorScale = 0;
    std::string lightSampling;
    std::string factorControl;
    std::string relativeError;
    int mediumBins = 0;
    std::string mediumBinPooling;
    std::string cost;
    long long minIterationSamples = 0;
    int earsStartDepth = 0;
    int64_t earsMinSamples = -1;
    int64_t cacheUsableSamples = 0;
    int64_t cacheEarlyUse = -1;
    std::string checkpoints;  // "5,10,20"
    std::optional<uint64_t> seed;
    bool quiet = false;
    std::string resolution;  // WxH

    void addTo(CLI::App* app) {
        app->add_option("scene", sceneFile, "Mitsuba XML scene file")
            ->required()
            ->check(CLI::ExistingFile)
            ->check(CLI::Validator(
                [](const std::string& v) {
                    std::error_code ec;
                    return std::filesystem::is_regular_file(v, ec)
                               ? std::string()
                               : "'" + v + "' is not a regular file (a device or pipe?)";
                },
                "a scene file"));
        app->add_option("-D,--define", defines,
                        "Set a scene <default> value: -D name=value (repeatable)");
        app->add_option("--spp", spp, "Samples per pixel (default: the scene's sample_count)")
            ->check(integerIn(1, 1 << 30, "a whole number of samples from 1 to 2^30"));
        app->add_option(
               "--time", seconds,
               "Time budget in seconds (default: the scene's recursive_path budget, if any)")
            ->check(finiteIn(1e-9, 1e9, "a number of seconds from 1e-9 to 1e9"));
        app->add_option("--rrs", rrs,
                        "Russian roulette / splitting method: " + ears::rrsNamesHelp() +
                            "; a pair surface/medium (e.g. classic/ears-rrs) sets one per "
                            "vertex kind")
            ->check(nonEmpty("a method name"));
        app->add_option("--rrs-surface", rrsSurface,
                        "Method at surface vertices (default: the --rrs method)")
            ->check(nonEmpty("a method name"));
        app->add_option("--rrs-medium", rrsMedium,
                        "Method at medium vertices (default: the --rrs method)")
            ->check(nonEmpty("a method name"));
        app->add_option(
               "--rr-depth", rrDepth,
               "First depth of classic RR, also during pre-training (default: scene's, or 5)")
            ->check(integerIn(1, 1 << 20, "a depth from 1 to 2^20"));
        app->add_option("--max-depth", maxDepth,
                        "Maximum path depth, Mitsuba semantics (-1 unlimited, 1 = emitters only)")
            ->check(CLI::Validator(
                [](const std::string& v) {
                    if (v == "-1") return std::string();
                    return integerIn(1, kMaxFiniteDepth,
                                     "-1 (unlimited) or a depth from 1 to 65536")(v);
                },
                "-1 or 1..65536"));
        app->add_option("--splitting-min", splittingMin,
                        "Smallest learned RRS factor (default 0.05)")
            ->check(finiteIn(1e-6, 1.0, "a factor from 1e-6 to 1"));
        app->add_option("--splitting-max", splittingMax, "Largest learned RRS factor (default 20)")
            ->check(finiteIn(1.0, 1e6, "a factor from 1 to 1e6"));
        app->add_option(
               "--outlier-rejection", outlierRejection,
               "Camera samples with the largest error dropped per pass from V and C "
               "(default: 0.001 % of the pixels, i.e. 10 at 1 Mpx; kept fractional on small "
               "images, 0.16 a pass at 128x128)")
            ->check(integerIn(0, 1 << 30, "a whole number of samples >= 0"));
        app->add_option("--memory-cap", memoryCapMiB,
                        "Statistics cache memory cap in MiB (default 24)")
            ->check(finiteIn(0.001, 1 << 20, "a finite number of MiB from 0.001 to 2^20"));
        app->add_option(
               "--cache-history", cacheHistory,
               "Weight of earlier iterations' statistics at each cache rebuild (default 1: "
               "keep all, as the authors; below 1 decays them geometrically)")
            ->check(finiteIn(0.0, 1.0, "a weight from 0 to 1"));
        app->add_option(
               "--split-variance", splitVariance,
               "Variance behind EARS-RRS' splitting factor: 'within' (among the continuations "
               "of split vertices; the default) or 'bin' (the whole cache bin, as the authors)")
            ->check(CLI::IsMember({"within", "bin"}));
        app->add_option("--split-rounding", splitRounding,
                        "How EARS-RRS' splitting factor treats the rounding of a factor to a "
                        "whole number of continuations: 'ignore' (as the paper; the default) or "
                        "'model' (counts the variance it adds)")
            ->check(CLI::IsMember({"model", "ignore"}));
        app->add_option("--image-factor-scale", imageFactorScale,
                        "Multiplies the EARS methods' image factor sqrt(C/V) in every decision, "
                        "for sensitivity studies (default 1, the paper's fixed point)")
            ->check(finiteIn(1e-3, 1e3, "a factor from 0.001 to 1000"));
        app->add_option(
               "--integrator", integrator,
               "path, volpath, volpathmis or recursive_path (checked; the integrator follows "
               "the scene: with media the volumetric one, without media the surface one)")
            ->check(nonEmpty("an integrator name"));
        app->add_option("--factor-control", factorControl,
                        "Image factor of the learning methods: 'guarded' (damped, and back to "
                        "the best iteration's factor after a measurably less efficient "
                        "iteration; the default) or 'paper' (each iteration's sqrt(C/V), as "
                        "the EARS authors)")
            ->check(CLI::IsMember({"guarded", "paper"}));
        app->add_option("--relative-error", relativeError,
                        "How the learning methods weigh a sample's error against its pixel "
                        "estimate I: 'relmse' (1/(I^2+0.01), the relative MSE the renderer "
                        "reports; the default) or 'offset' (1/(I+0.01)^2, as the EARS authors)")
            ->check(CLI::IsMember({"relmse", "offset"}));
        app->add_option("--cost", cost,
                        "Cost model of the learning methods: 'rays' (every ray costs 1, as the "
                        "EARS authors; the default) or 'work' (rays plus density lookups and "
                        "majorant segments in media, weighted by their time measured at "
                        "start-up) or 'time' (work plus the fixed cost of a camera sample, "
                        "timed while rendering; not reproducible bit for bit)")
            ->check(CLI::IsMember({"rays", "work", "time"}));
        app->add_option("--min-iteration-samples", minIterationSamples,
                        "Fewest camera samples in an iteration of a learning method under an spp "
                        "budget (default 1048576, about one pass of a 1-Mpx image: iterations "
                        "start at that many spp / pixels; 1 gives the EARS authors' 1-spp start "
                        "at any resolution)")
            ->check(integerIn(1, 1LL << 40, "a whole number of samples from 1 to 2^40"));
        app->add_option("--ears-start-depth", earsStartDepth,
                        "First path depth at which EARS decides (default 2: every camera path "
                        "continues past its first vertex once, as ADRRS does; 1 is the EARS "
                        "authors', deciding at the camera ray's first vertex)")
            ->check(integerIn(1, 1 << 20, "a depth from 1 to 2^20"));
        app->add_option("--ears-min-samples", earsMinSamples,
                        "Fewest samples a statistics-cache bin needs before EARS decides from it "
                        "(default 256; a thinner bin gives classic RR's factor, as an empty one "
                        "does; 0 decides from any bin with samples)")
            ->check(integerIn(0, 1LL << 40, "a whole number of samples from 0 to 2^40"));
        app->add_option(
               "--cache-usable-samples", cacheUsableSamples,
               "Samples a statistics-cache bin needs before the learning methods decide "
               "from it (default 40,000, the EARS authors'; a leaf splits at half as many)")
            ->check(integerIn(1, 1LL << 40, "a whole number of samples from 1 to 2^40"));
        app->add_option("--cache-early-use", cacheEarlyUse,
                        "Fewest samples a statistics-cache bin at surfaces needs to be used "
                        "below the usable count, once the estimates of it and its seven "
                        "siblings have predicted their next samples better than the coarser "
                        "node's (default 256; 0: the count alone decides, as the EARS "
                        "authors')")
            ->check(integerIn(0, 1LL << 40, "a whole number of samples from 0 to 2^40"));
        app->add_option("--checkpoints", checkpoints,
                        "Comma-separated times in seconds (e.g. 5,10,20,40): the image a render "
                        "stopped then would output is written as <stem>_t<time>.exr (render) or "
                        "its relMSE recorded (compare), so one render gives error over time")
            ->check(nonEmpty("times in seconds such as 5,10,20"));
        app->add_option("--medium-bins", mediumBins,
                        "Direction bins of the statistics cache at medium vertices: 1, 4 or 16 "
                        "(default: by the medium's phase function, 1 for |g| <= 0.2, 4 up to "
                        "0.3, 16 beyond)")
            ->check(CLI::IsMember({1, 4, 16}));
        app->add_option("--medium-bin-pooling", mediumBinPooling,
                        "'adaptive' (the default): each medium node of the statistics cache "
                        "decides from its direction bins or from all its directions pooled, "
                        "whichever predicted its samples better; 'off': from its bins (or a "
                        "coarser node's), as at surfaces")
            ->check(CLI::IsMember({"adaptive", "off"}));
        app->add_option("--light-sampling", lightSampling,
                        "Direct-light estimators: 'mis' (the default), or one strategy alone "
                        "as a self-check: 'nee' (light sampling) or 'bsdf' (BSDF and phase "
                        "sampling); each alone is unbiased, so the image must not change")
            ->check(CLI::IsMember({"mis", "nee", "bsdf"}));
        app->add_option("--seed", seed,
                        "Random seed (default: the sampler's seed in the scene; the image depends "
                        "only on it)")
            ->check(unsignedSeed());
        app->add_option("--threads", threads, "Worker threads (default: all cores)")
            ->check(integerIn(0, 4096, "a thread count from 0 (all cores) to 4096"));
        app->add_option("--res", resolution,
                        "Override the film size, e.g. 512x512 (drops any crop window)");
        app->add_flag("-q,--quiet", quiet, "No progress bar and no info messages");
    }

    // --checkpoints as ascending positive seconds; an input error otherwise.
    std::vector<double> checkpointTimes() const {
        std::vector<double> out;
        std::stringstream list(checkpoints);
        // getline yields no empty last item: a trailing comma is checked apart.
        if (!checkpoints.empty() && checkpoints.back() == ',')
            throw ears::InputError(
                "--checkpoints expects increasing positive seconds such as 5,10,20, got '" +
                checkpoints + "'");
        for (std::string item; std::getline(list, item, ',');) {
            size_t used = 0;
            double t = 0;
            try {
                t = std::stod(item, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != item.size() || !(t > 0) || !std::isfinite(t) ||
                (!out.empty() && t <= out.back()))
                throw ears::InputError(
                    "--checkpoints expects increasing positive seconds such "
                    "as 5,10,20, got '" +
                    checkpoints + "'");
            out.push_back(t);
        }
        return out;
    }

    ears::SessionOptions session() const {
        ears::SessionOptions o;
        if (spp > 0) o.spp = spp;
        if (seconds > 0) o.seconds = seconds;
        if (!rrs.empty()) o.rrs = rrs;
        if (!rrsSurface.empty()) o.rrsSurface = rrsSurface;
        if (!rrsMedium.empty()) o.rrsMedium = rrsMedium;
        if (rrDepth >= 0) o.rrDepth = rrDepth;
        if (maxDepth != -2) o.maxDepth = maxDepth;
        if (!integrator.empty()) o.integrator = integrator;
        if (splittingMin > 0) o.splittingMin = splittingMin;
        if (splittingMax > 0) o.splittingMax = splittingMax;
        if (outlierRejection >= 0) o.outlierRejection = outlierRejection;
        if (memoryCapMiB > 0) o.memoryCapMiB = memoryCapMiB;
        if (cacheHistory >= 0) o.cacheHistory = cacheHistory;
        if (!splitVariance.empty()) o.withinVertexVariance = splitVariance == "within";
        if (!splitRounding.empty()) o.splitRoundingModelled = splitRounding == "model";
        if (imageFactorScale > 0) o.imageFactorScale = imageFactorScale;
        if (!lightSampling.empty()) o.lightSampling = lightSampling;
        if (!factorControl.empty()) o.factorControl = factorControl;
        if (!relativeError.empty()) o.relativeError = relativeError;
        if (mediumBins > 0) o.mediumBins = mediumBins;
        if (!mediumBinPooling.empty()) o.adaptiveMediumPooling = mediumBinPooling == "adaptive";
        if (!cost.empty()) o.cost = cost;
        if (minIterationSamples > 0) o.minIterationSamples = minIterationSamples;
        if (earsStartDepth > 0) o.earsStartDepth = earsStartDepth;
        if (earsMinSamples >= 0) o.earsMinSamples = uint64_t(earsMinSamples);
        if (cacheEarlyUse >= 0) o.cacheEarlyUse = uint64_t(cacheEarlyUse);
        if (cacheUsableSamples > 0) {
            o.cacheUsableThreshold = uint64_t(cacheUsableSamples);
            o.cacheSplitThreshold = std::max<uint64_t>(uint64_t(cacheUsableSamples) / 2, 1);
        }
        o.seed = seed;
        o.progress = !quiet;
        return o;
    }

    std::unique_ptr<ears::Scene> load() const {
        ears::LoadOptions load;
        load.defines = parseDefines(defines);
        if (!resolution.empty()) {
            int w = 0, h = 0;
            char x = 0;
            std::istringstream in(resolution);
            if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w <= 0 || h <= 0 || !in.eof())
                throw ears::InputError("--res expects WIDTHxHEIGHT, e.g. 512x384, got '" +
                                       resolution + "'");
            if ((long long)w * h > ears::kMaxFilmPixels)
                throw ears::InputError("--res " + resolution + " is " +
                                       std::to_string((long long)w * h) +
                                       " pixels, more than the 2^28 (16384 x 16384) supported");
            load.filmWidth = w;
            load.filmHeight = h;
        }
        const auto start = std::chrono::steady_clock::now();
        std::unique_ptr<ears::Scene> scene = ears::loadScene(sceneFile, load);
        std::ostringstream took;
        took << std::fixed << std::setprecision(2)
             << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ears::logInfo("loaded " + sceneFile + " in " + took.str() + " s");
        return scene;
    }
};

// Thrown by a rank whose set-up failed somewhere else: it exits with the code, silently
// (the failing rank has said why).
struct FailedElsewhere {
    int code;
};

// Runs the set-up steps of a render (loading, output checks) on every rank and agrees on
// the outcome, so that a rank that cannot start never leaves the others waiting in the
// render's first collective: if any rank failed, the lowest such rank prints its error
// (naming itself, unless it is rank 0) and every rank exits with that error's code.
template <class F>
void agreeOnSetUp(const ears::ProcessGroup& group, F&& setUp) {
    if (!group.distributed()) {
        setUp();
        return;
    }
    double code = 0;
    std::string message;
    try {
        setUp();
    } catch (const ears::InputError& e) {
        code = 2, message = e.what();
    } catch (const std::exception& e) {
        code = 1, message = e.what();
    }
    const double mine[] = {code};
    const std::vector<double> all = group.gather(mine);
    for (int r = 0; r < group.size(); ++r) {
        if (all[size_t(r)] == 0) continue;
        if (r == group.rank())
            std::cerr << "error: " << (r > 0 ? "rank " + std::to_string(r) + ": " : "") << message
                      << std::endl;
        throw FailedElsewhere{int(all[size_t(r)])};
    }
}

// independentSeed: a reference's own random sequence, unless --seed chose one.
int renderCommand(const CommonOptions& common, std::string output, ears::SessionOptions options,
                  const ears::ProcessGroup& group, bool independentSeed = false) {
    std::unique_ptr<ears::Scene> scene;
    if (output.empty())
        output = "out/" + std::filesystem::path(common.sceneFile).stem().string() + ".exr";
    ears::OutputPaths paths;
    std::vector<double> times;
    agreeOnSetUp(group, [&] {
        paths = ears::outputPathsFor(output);
        times = common.checkpointTimes();
        scene = common.load();
        ears::checkSessionOptions(*scene, options);
        // Before rendering: an unwritable output must not throw away a finished image. Only
        // rank 0 writes.
        if (group.isRoot()) ears::checkOutputLocation(paths.exr);
    });
    if (independentSeed && !options.seed)
        options.seed = scene->sampler.seed + ears::kReferenceSeedOffset;
    options.group = &group;
    std::signal(SIGINT, onInterrupt);
    std::signal(SIGTERM, onInterrupt);  // what cluster schedulers and `timeout` send
    // What `mpirun` forwards to every rank without killing them (docs/mpi.md).
    std::signal(SIGUSR1, onInterrupt);
    // Said once the Ctrl-C handler is in place: from here on an interrupt writes an image.
    ears::logInfo("rendering " + common.sceneFile + " (Ctrl-C writes the image rendered so far)");
    if (!times.empty()) {
        options.checkpoints.seconds = times;
        options.checkpoints.callback = [paths, &group](const ears::Checkpoint& c) {
            if (!group.isRoot()) return;  // every rank holds the image; rank 0 writes it
            std::ostringstream name;
            name << paths.stem << "_t" << c.target;
            const std::filesystem::path dir = std::filesystem::path(name.str()).parent_path();
            if (!dir.empty()) std::filesystem::create_directories(dir);
            ears::OutputFileSet files;
            files.writeWith(name.str() + ".exr", [&](const std::string& temporary) {
                ears::writeExr(temporary, c.image);
            });
            const nlohmann::json j = {
                {"target_seconds", c.target}, {"seconds", c.seconds}, {"spp", c.spp}};
            files.write(name.str() + ".json", j.dump(2) + "\n");
            files.commit();
        };
    }
    // The handlers stay while the outputs are written: a signal then (one request sent
    // twice, or a late one) must not kill the process before the image is on disk.
    ears::SessionResult result = ears::runRenderSession(*scene, options, &gCancel);
    // Every rank holds the whole image now; rank 0 writes it.
    if (!group.isRoot()) return result.run.interrupted ? 130 : 0;
    ears::writeRenderOutputs(paths, result.images, result.stats);
    if (!result.iterations.empty() && !common.quiet)
        std::cout << ears::iterationTable(result.iterations);
    std::cout << ears::renderSummary(result.stats, paths) << std::endl;
    return result.run.interrupted ? 130 : 0;
}

// A reference rendered with the same seed shares its first samples with the compared
// renders, which then look better than they are; `ears reference` avoids it by default.
void warnIfReferenceSharesSeed(const std::string& referencePath, uint64_t seed) {
    const std::filesystem::path stats =
        std::filesystem::path(referencePath).replace_extension(".json");
    std::ifstream in(stats);
    if (!in) return;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        if (j.contains("seed") && j["seed"].get<uint64_t>() == seed)
            ears::logWarning(
                referencePath + " was rendered with seed " + std::to_string(seed) +
                ", the seed of these renders: they share its first samples and their "
                "errors are underestimated (render the reference with another --seed)");
    } catch (const std::exception&) {
        // Not our statistics file: nothing to check.
    }
}

int compareCommand(const CommonOptions& common, const std::string& referencePath,
                   const std::string& methods, const std::string& baseline,
                   const std::string& output, bool factorMaps) {
    std::unique_ptr<ears::Scene> scene = common.load();
    const ears::Image reference = ears::readImage(referencePath);
    // A NaN or infinite reference pixel would make every relMSE meaningless (it read 1e30).
    size_t nonFinite = 0;
    for (const ears::Rgb& p : reference.pixels()) nonFinite += p.isFinite() ? 0 : 1;
    if (nonFinite > 0)
        throw ears::InputError(referencePath + ": the reference has " + std::to_string(nonFinite) +
                               " pixels with NaN or infinite values; errors against it are "
                               "meaningless (render it again)");
    ears::ComparisonOptions options;
    std::stringstream list(methods);
    for (std::string m; std::getline(list, m, ',');) {
        if (m.empty())
            throw ears::InputError("--methods '" + methods +
                                   "': expected method names separated by single commas");
        options.methods.push_back(ears::canonicalRrsName(m));  // fails before any render
    }
    if (options.methods.empty() || methods.back() == ',')
        throw ears::InputError("--methods '" + methods +
                               "': expected method names separated by single commas");
    options.baseline = ears::canonicalRrsName(baseline);
    if (reference.width() != scene->film.regionWidth() ||
        reference.height() != scene->film.regionHeight())
        throw ears::InputError(
            referencePath + ": reference is " + std::to_string(reference.width()) + "x" +
            std::to_string(reference.height()) + ", the render is " +
            std::to_string(scene->film.regionWidth()) + "x" +
            std::to_string(scene->film.regionHeight()) + " (use the same --res)");
    options.session = common.session();
    // Each row renders its method from --methods; a --rrs would be silently overridden.
    if (options.session.rrs)
        throw ears::InputError("compare: --rrs '" + *options.session.rrs +
                               "' is not used; name the methods in --methods (per-kind pairs "
                               "such as classic/ears-rrs included)");
    options.session.progress = false;
    options.session.factorMaps = factorMaps;
    warnIfReferenceSharesSeed(referencePath, options.session.seed.value_or(scene->sampler.seed));
    options.outputStem = output;
    options.checkpoints = common.checkpointTimes();
    if (output.empty() || output.back() == '/')
        throw ears::InputError("compare -o '" + output +
                               "' is a folder; give a stem such as out/compare");
    ears::checkOutputLocation(output + ".csv");
    std::signal(SIGINT, onInterrupt);
    std::signal(SIGTERM, onInterrupt);  // what cluster schedulers and `timeout` send
    // What `mpirun` forwards to every rank without killing them (docs/mpi.md).
    std::signal(SIGUSR1, onInterrupt);
    const std::vector<ears::ComparisonRow> rows =
        ears::compareMethods(*scene, reference, options, &gCancel);  // handlers kept, as above
    std::cout << ears::comparisonTable(rows);
    const std::filesystem::path dir = std::filesystem::path(output).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    ears::OutputFileSet files;
    files.write(output + ".csv", ears::comparisonCsv(rows));
    files.write(output + ".json", ears::comparisonJson(rows).dump(2) + "\n");
    files.commit();
    std::cout << "Wrote " << output << ".csv and " << output << ".json" << std::endl;
    return gCancel.load() ? 130 : 0;
}

// Reports an error and returns the exit code. On several ranks an error past the set-up may
// leave the others inside a collective, so the rank that failed names itself and ends the
// whole job (MPI_Abort): it exits non-zero rather than hanging.
int failed(const ears::ProcessGroup& group, const std::string& message, int code) {
    if (!group.distributed()) {
        std::cerr << "error: " << message << std::endl;
        return code;
    }
    std::cerr << "error: rank " << group.rank() << " of " << group.size() << ": " << message
              << std::endl;
#ifdef EARS_MPI
    static_cast<const ears::MpiProcessGroup&>(group).abort(code);
#endif
    return code;
}

}  // namespace

int main(int argc, char** argv) {
    // Under mpirun/srun this process is one rank of a render on several processes; anywhere
    // else (and in a build without MPI) it renders alone.
    const ears::ProcessGroup* group = &ears::singleProcess();
#ifdef EARS_MPI
    std::unique_ptr<ears::MpiProcessGroup> mpi;
    if (ears::MpiProcessGroup::launchedByMpi()) {
        mpi = std::make_unique<ears::MpiProcessGroup>(&argc, &argv);
        group = mpi.get();
    }
#endif
    CLI::App app{
        "ears: a path tracer for surfaces and participating media with "
        "efficiency-aware Russian roulette and splitting"};
    app.require_subcommand(0, 1);

    CommonOptions renderOpts, referenceOpts, compareOpts;
    std::string renderOutput, referenceOutput, compareOutput = "out/compare", referenceImage;
    std::string methods = "classic,adrrs,ears-rrs", baseline = "classic";
    bool aov = false, variance = false, factorMaps = false, compareFactorMaps = false;

    CLI::App* render =
        app.add_subcommand("render", "Render a Mitsuba XML scene (the default command)");
    renderOpts.addTo(render);
    render->add_option("-o,--output", renderOutput,
                       "Output path; writes <stem>.exr, <stem>.png and <stem>.json (default "
                       "out/<scene name>.exr)");
    render->add_flag("--aov", aov, "Add albedo and normal layers to the EXR");
    render->add_flag("--variance", variance, "Add a per-pixel sample-variance layer to the EXR");
    render->add_flag(
        "--rrs-maps", factorMaps,
        "Write false-colour maps of the mean RRS factor at depths 1-3, surface and medium "
        "vertices apart (<stem>_rrs_surface_d1.png, <stem>_rrs_medium_d1.png ...)");

    CLI::App* reference = app.add_subcommand(
        "reference", "Render a long, low-noise reference image (default 4096 spp, classic RR)");
    referenceOpts.addTo(reference);
    reference->add_option("-o,--output", referenceOutput,
                          "Output EXR (default out/<scene name>_ref.exr)");

    CLI::App* compare = app.add_subcommand(
        "compare",
        "Render with several RRS methods at equal time or spp and report relMSE and speed-ups");
    compareOpts.addTo(compare);
    compare->add_option("--reference", referenceImage, "Reference EXR (from `ears reference`)")
        ->required()
        ->check(CLI::ExistingFile);
    compare->add_option("--methods", methods,
                        "Comma-separated methods (default classic,adrrs,ears-rrs)");
    compare->add_option("--baseline", baseline,
                        "Method the speed-ups are relative to (default classic)");
    compare->add_option("-o,--output", compareOutput,
                        "Output stem: <stem>.csv, <stem>.json, <stem>_<method>.exr (with its "
                        ".png, .json and a false-colour relative-error map _error.png)");
    compare->add_flag("--rrs-maps", compareFactorMaps,
                      "Also write each method's RRS factor maps at depths 1-3 "
                      "(<stem>_<method>_rrs_surface_d1.png ...)");

    std::string cloudPath;
    ears::CloudParams cloud;
    CLI::App* generateCloud = app.add_subcommand(
        "generate-cloud",
        "Write the procedural cloud density of scenes/cloud.xml as an OpenVDB file");
    generateCloud->add_option("output", cloudPath, "Output .vdb file")->required();
    generateCloud
        ->add_option("--resolution", cloud.resolution, "Voxels along the longest axis (default 96)")
        ->check(CLI::Range(8, 8192));
    generateCloud->add_option("--seed", cloud.seed, "Noise seed (default 7)")
        ->check(unsignedSeed());
    generateCloud
        ->add_option("--clouds", cloud.clouds,
                     "A sparse cloudscape of this many smaller clouds (default 1: the single "
                     "cloud of scenes/cloud.xml)")
        ->check(CLI::Range(1, 256));

    // `ears scene.xml ...` means `ears render scene.xml ...`.
    std::vector<std::string> args(argv + 1, argv + argc);
    const bool known =
        !args.empty() && (args[0] == "render" || args[0] == "reference" || args[0] == "compare" ||
                          args[0] == "generate-cloud" || args[0] == "-h" || args[0] == "--help");
    if (!args.empty() && !known) args.insert(args.begin(), "render");
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    try {
        app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        // Help and version requests exit 0; every command-line mistake exits 2, like a bad scene.
        return app.exit(e) == 0 ? 0 : 2;
    }
    if (*generateCloud) {
        if (group->distributed()) {
            if (group->isRoot())
                std::cerr << "error: generate-cloud writes one file; run it without mpirun"
                          << std::endl;
            return 2;
        }
        try {
            // Brick by brick, so that a cloud far too large to hold densely (2048 voxels
            // across is 3 * 10^9 voxels in its box) is written in memory that follows its
            // active voxels. The cloud spans x in [-2, 2], y in [0, 2], z in [-1.4, 1.4].
            const auto start = std::chrono::steady_clock::now();
            int res[3];
            ears::cloudResolution(cloud, res);
            const float voxel = 4.0f / float(res[0]);
            const size_t active = ears::writeVdbBricks(
                cloudPath, res, voxel,
                ears::Vec3(-2.0f + 0.5f * voxel, 0.5f * voxel, -1.4f + 0.5f * voxel),
                [&](const ears::SparseGrid::BrickCoord& b, float* values) {
                    return ears::makeCloudBrick(cloud, b.x, b.y, b.z, values);
                });
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::cout << "Wrote " << cloudPath << " (" << res[0] << "x" << res[1] << "x" << res[2]
                      << " voxels, " << active << " active, " << std::fixed << std::setprecision(1)
                      << seconds << " s)" << std::endl;
            return 0;
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << std::endl;
            return 1;
        }
    }
    CommonOptions* active = *render      ? &renderOpts
                            : *reference ? &referenceOpts
                            : *compare   ? &compareOpts
                                         : nullptr;
    if (!active) {
        std::cout << app.help();
        return 0;
    }
    ears::setLogQuiet(active->quiet);
    // Other ranks say nothing: rank 0 speaks for the render (errors still name their rank).
    if (!group->isRoot()) ears::setLogSink([](const std::string&, const std::string&) {});
    int defaultThreads = int(tbb::info::default_concurrency());
#ifdef EARS_MPI
    // Ranks sharing a machine share its cores.
    if (group->distributed()) defaultThreads = ears::MpiProcessGroup::defaultThreads();
#endif
    const int threads = active->threads > 0 ? active->threads : defaultThreads;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    // The integrators recurse once per path vertex, up to the depth cap of 1000: EARS-RRS on
    // dense-cloud needs between 1 and 2 MiB of stack in the Release build
    // (docs/performance.md, "Sanitizer runs"), and sanitizer builds need several times more,
    // beyond oneTBB's default of 4 MiB per worker. The stacks are reserved, not committed.
    tbb::global_control stack(tbb::global_control::thread_stack_size, size_t(64) << 20);
    try {
        if (group->distributed() && *compare) {
            if (group->isRoot())
                std::cerr << "error: compare runs on one process; render each method with "
                             "`mpirun ... ears render --rrs <method>` instead"
                          << std::endl;
            return 2;
        }
        if (*compare) {
            compareOpts.threads = threads;
            return compareCommand(compareOpts, referenceImage, methods, baseline, compareOutput,
                                  compareFactorMaps);
        }
        ears::SessionOptions options = active->session();
        options.threads = threads;
        if (*reference) {
            if (!options.spp && !options.seconds) options.spp = 4096;
            if (!options.rrs) options.rrs = "classic";
            std::string out =
                referenceOutput.empty()
                    ? "out/" + std::filesystem::path(active->sceneFile).stem().string() + "_ref.exr"
                    : referenceOutput;
            if (!group->isRoot()) options.progress = false;
            return renderCommand(*active, out, options, *group, /*independentSeed=*/true);
        }
        options.auxiliary = aov;
        options.varianceLayer = variance;
        options.factorMaps = factorMaps;
        if (!group->isRoot()) options.progress = false;
        return renderCommand(*active, renderOutput, options, *group);
    } catch (const FailedElsewhere& f) {
        return f.code;
    } catch (const ears::InputError& e) {
        return failed(*group, e.what(), 2);
    } catch (const std::bad_alloc&) {
        return failed(*group,
                      "out of memory: the scene, its film or the statistics cache needs more "
                      "memory than is available",
                      1);
    } catch (const std::exception& e) {
        return failed(*group, e.what(), 1);
    }
}
