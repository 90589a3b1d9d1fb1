// "Skip what a scene does not need": on a scene without media the renderer must run no
// medium code. Renders the same media-free scene as requested by `path` and by `volpath`
// (the session picks the surface integrator for both) and, for contrast, with the
// volumetric integrator forced on, all in one run. Usage:
//   media_overhead_bench [scene.xml] [--spp N] [--res N] [--repeat K]
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/log.h"
#include "render/render_session.h"
#include "scene/loader.h"
#include "scene/scene.h"

using namespace ears;

int main(int argc, char** argv) {
    CLI::App app{"Cost of medium code on a scene without media"};
    std::string scenePath = std::string(EARS_BENCH_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    int spp = 32, res = 256, repeat = 3, threads = 0;
    app.add_option("scene", scenePath, "Scene file without media");
    app.add_option("--spp", spp, "Samples per pixel per render");
    app.add_option("--res", res, "Square film resolution");
    app.add_option("--repeat", repeat, "Renders per variant, interleaved (best kept)");
    app.add_option("--threads", threads, "Threads (default all)");
    CLI11_PARSE(app, argc, argv);
    const int nThreads = threads > 0 ? threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(nThreads));
    setLogQuiet(true);
    LoadOptions load;
    load.filmWidth = load.filmHeight = res;
    auto scene = loadScene(scenePath, load);
    if (scene->hasMedia()) {
        std::cerr << scenePath << ": this benchmark needs a scene without media\n";
        return 2;
    }
    struct Variant {
        const char* name;
        const char* integrator;
        bool forceVolumetric;
    };
    const Variant variants[] = {{"path", "path", false},
                                {"volpath requested", "volpath", false},
                                {"volumetric integrator forced", "volpath", true}};
    double best[3] = {0, 0, 0};
    std::string used[3];
    for (int r = 0; r < repeat; ++r)
        for (int v = 0; v < 3; ++v) {
            SessionOptions options;
            options.spp = spp;
            options.rrs = "classic";
            options.integrator = variants[v].integrator;
            options.forceVolumetricIntegrator = variants[v].forceVolumetric;
            options.threads = nThreads;
            const SessionResult result = runRenderSession(*scene, options, nullptr);
            best[v] = std::max(best[v], result.stats["rays_per_second"].get<double>());
            used[v] = result.stats["integrator"].get<std::string>();
        }
    nlohmann::json out;
    out["scene"] = scenePath;
    out["threads"] = nThreads;
    out["resolution"] = res;
    out["spp"] = spp;
    for (int v = 0; v < 3; ++v)
        out["variants"][variants[v].name] = {{"integrator_used", used[v]},
                                             {"rays_per_second", best[v]},
                                             {"ratio_to_path", best[v] / best[0]}};
    std::cout << out.dump(2) << std::endl;
    return 0;
}
