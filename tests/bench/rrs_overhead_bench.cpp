// Overhead of the learning methods: rays/s of each RRS method on the same scene, the same
// threads and the same spp budget, measured in one run (machines here are noisy, so only
// the ratios within one run are meaningful). Usage:
//   rrs_overhead_bench [scene.xml] [--spp N | --time S] [--res N] [--methods a,b,c] [--repeat K]
// A time budget runs the learning loop's real schedule (1 s iterations, doubling every 8);
// an spp budget of a few dozen spp is mostly 1-spp iterations and their per-iteration work.
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <algorithm>
#include <cmath>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/log.h"
#include "render/render_session.h"
#include "scene/loader.h"
#include "scene/scene.h"

using namespace ears;

int main(int argc, char** argv) {
    CLI::App app{"rays/s of RRS methods relative to classic RR"};
    std::string scenePath = std::string(EARS_BENCH_SHARED_DIR) + "/scenes/ears-cbox/cbox.xml";
    if (!std::filesystem::exists(scenePath))
        scenePath = std::string(EARS_BENCH_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    int spp = 64, res = 256, repeat = 2, threads = 0;
    std::string methods = "classic,ears-rrs,adrrs";
    app.add_option("scene", scenePath, "Scene file");
    double seconds = 0;
    app.add_option("--spp", spp, "Samples per pixel per render");
    app.add_option("--time", seconds, "Seconds per render instead of an spp budget");
    app.add_option("--res", res, "Square film resolution");
    app.add_option("--methods", methods, "Methods; the first is the baseline");
    app.add_option("--repeat", repeat,
                   "Renders per method, interleaved (the best of each is kept)");
    app.add_option("--threads", threads, "Threads (default all)");
    CLI11_PARSE(app, argc, argv);
    const int nThreads = threads > 0 ? threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(nThreads));
    setLogQuiet(true);
    LoadOptions load;
    load.filmWidth = load.filmHeight = res;
    auto scene = loadScene(scenePath, load);

    std::vector<std::string> list;
    std::stringstream ss(methods);
    for (std::string m; std::getline(ss, m, ',');) list.push_back(m);
    std::vector<double> best(list.size(), 0.0);
    std::vector<std::vector<double>> rates(list.size()), costs(list.size());
    std::vector<nlohmann::json> stats(list.size());
    // Interleave methods so slow drifts of the machine hit all of them alike; the ratio of
    // each round is taken within the round, and the median over rounds is reported.
    for (int r = 0; r < repeat; ++r)
        for (size_t i = 0; i < list.size(); ++i) {
            SessionOptions options;
            if (seconds > 0)
                options.seconds = seconds;
            else
                options.spp = spp;
            options.rrs = list[i];
            options.threads = nThreads;
            const SessionResult result = runRenderSession(*scene, options, nullptr);
            const double rate = result.stats["rays_per_second"].get<double>();
            rates[i].push_back(rate);
            costs[i].push_back(result.stats["mean_cost_per_sample"].get<double>());
            if (rate > best[i]) {
                best[i] = rate;
                stats[i] = result.stats;
            }
        }
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    // The per-round ratios scatter by several per cent on this shared machine: report
    // their mean with a 95 % interval (Student t, normal beyond 30 rounds) as well.
    const auto meanOf = [](const std::vector<double>& v) {
        double sum = 0;
        for (double x : v) sum += x;
        return v.empty() ? 0.0 : sum / double(v.size());
    };
    const auto ci95 = [&](const std::vector<double>& v) {
        const size_t n = v.size();
        if (n < 2) return std::vector<double>{};
        const double m = meanOf(v);
        double squares = 0;
        for (double x : v) squares += (x - m) * (x - m);
        static const double t975[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                      2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                      2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                      2.060,  2.056, 2.052, 2.048, 2.045};
        const double t = n - 1 <= 29 ? t975[n - 2] : 1.96;
        const double half = t * std::sqrt(squares / double(n - 1) / double(n));
        return std::vector<double>{m - half, m + half};
    };
    nlohmann::json out;
    out["scene"] = scenePath;
    out["threads"] = nThreads;
    out["resolution"] = res;
    out["repeat"] = repeat;
    if (seconds > 0)
        out["seconds"] = seconds;
    else
        out["spp"] = spp;
    for (size_t i = 0; i < list.size(); ++i) {
        std::vector<double> ratios;
        for (int r = 0; r < repeat; ++r)
            ratios.push_back(rates[0][size_t(r)] > 0 ? rates[i][size_t(r)] / rates[0][size_t(r)]
                                                     : 0.0);
        out["methods"][list[i]] = {{"rays_per_second_best", best[i]},
                                   {"rays_per_second_per_round", rates[i]},
                                   {"rays_per_sample_per_round", costs[i]},
                                   {"ratio_to_" + list[0] + "_of_best", best[i] / best[0]},
                                   {"ratio_to_" + list[0] + "_per_round", ratios},
                                   {"ratio_to_" + list[0] + "_median", median(ratios)},
                                   {"ratio_to_" + list[0] + "_mean", meanOf(ratios)},
                                   {"ratio_to_" + list[0] + "_mean_95ci", ci95(ratios)},
                                   {"wall_seconds", stats[i]["wall_seconds"]},
                                   {"rays", stats[i]["rays"]}};
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
}
