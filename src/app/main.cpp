// The `ears` command line: render a Mitsuba scene (the default command).
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "render/render_report.h"
#include "render/render_session.h"
#include "scene/loader.h"

namespace {

std::atomic<bool> gCancel{false};

extern "C" void onInterrupt(int) {
    // First Ctrl-C: finish the tiles in flight and write the image; second: quit now.
    if (gCancel.exchange(true)) std::_Exit(130);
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

int renderCommand(const std::string& sceneFile, const std::string& output,
                  const std::vector<std::string>& defines, ears::SessionOptions options,
                  bool quiet) {
    ears::LoadOptions load;
    load.defines = parseDefines(defines);
    std::unique_ptr<ears::Scene> scene = ears::loadScene(sceneFile, load);
    const std::string out = output.empty()
                                ? "out/" + std::filesystem::path(sceneFile).stem().string() + ".exr"
                                : output;
    const ears::OutputPaths paths = ears::outputPathsFor(out);
    options.progress = !quiet;
    std::signal(SIGINT, onInterrupt);
    ears::SessionResult result = ears::runRenderSession(*scene, options, &gCancel);
    std::signal(SIGINT, SIG_DFL);
    ears::writeRenderOutputs(paths, *result.film, result.stats, options.varianceLayer);
    std::cout << ears::renderSummary(result.stats, paths) << std::endl;
    return result.run.interrupted ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ears: a path tracer for surfaces and participating media with "
                 "efficiency-aware Russian roulette and splitting"};
    app.require_subcommand(0, 1);

    std::string sceneFile, output;
    std::vector<std::string> defines;
    ears::SessionOptions options;
    int spp = 0;
    double seconds = 0;
    std::string rrs, integrator;
    int rrDepth = -1, maxDepth = -2;
    bool quiet = false;
    int threads = 0;

    CLI::App* render = app.add_subcommand("render", "Render a Mitsuba XML scene (the default command)");
    render->add_option("scene", sceneFile, "Mitsuba XML scene file")->required()->check(CLI::ExistingFile);
    render->add_option("-o,--output", output,
                       "Output path; writes <stem>.exr, <stem>.png and <stem>.json "
                       "(default out/<scene name>.exr)");
    render->add_option("-D,--define", defines, "Set a scene <default> value: -D name=value (repeatable)");
    render->add_option("--spp", spp, "Samples per pixel (default: the scene's sample_count)")
        ->check(CLI::PositiveNumber);
    render->add_option("--time", seconds, "Time budget in seconds (stops at the budget)")
        ->check(CLI::PositiveNumber);
    render->add_option("--rrs", rrs, "Russian roulette / splitting method: " + ears::rrsNamesHelp());
    render->add_option("--rr-depth", rrDepth, "First depth at which classic RR applies (default: scene's, or 5)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--max-depth", maxDepth, "Maximum path depth, Mitsuba semantics (-1 unlimited)")
        ->check(CLI::Range(-1, 1 << 20));
    render->add_option("--integrator", integrator, "Override the scene's integrator (path)");
    render->add_option("--seed", options.seed, "Random seed (the image is a function of the seed only)");
    render->add_option("--threads", threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    render->add_flag("--aov", options.auxiliary, "Add albedo and normal layers to the EXR");
    render->add_flag("--variance", options.varianceLayer, "Add a per-pixel sample-variance layer to the EXR");
    render->add_flag("-q,--quiet", quiet, "No progress bar and no info messages");

    // `ears scene.xml ...` means `ears render scene.xml ...`.
    std::vector<std::string> args(argv + 1, argv + argc);
    const bool needsDefault = !args.empty() && args[0] != "render" && args[0] != "-h" &&
                              args[0] != "--help";
    if (needsDefault) args.insert(args.begin(), "render");
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    try {
        app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    if (!*render) {
        std::cout << app.help();
        return 0;
    }
    if (spp > 0) options.spp = spp;
    if (seconds > 0) options.seconds = seconds;
    if (!rrs.empty()) options.rrs = rrs;
    if (rrDepth >= 0) options.rrDepth = rrDepth;
    if (maxDepth != -2) options.maxDepth = maxDepth;
    if (!integrator.empty()) options.integrator = integrator;
    ears::setLogQuiet(quiet);

    const int cores = int(tbb::info::default_concurrency());
    options.threads = threads > 0 ? threads : cores;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(options.threads));
    try {
        return renderCommand(sceneFile, output, defines, options, quiet);
    } catch (const ears::InputError& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 1;
    }
}
