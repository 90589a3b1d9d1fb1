// Time of the structural check of an OpenVDB file (media/vdb_file_check.h), which runs
// before OpenVDB reads the file, against the whole load (loadVdbGrid) of the same file.
//
//   ./build/tests/bench/vdb_check_bench <file.vdb> [--grid density] [--repeat 3]
//
// Prints the best of `repeat` times of each, with the file in the page cache.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>

#include "core/error.h"
#include "media/vdb_file_check.h"
#include "media/vdb_grid.h"

namespace {

template <typename F>
double bestSeconds(int repeat, F&& f) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("Time of the OpenVDB file check against the whole grid load");
    std::string path, grid = "density";
    int repeat = 3;
    app.add_option("file", path, "OpenVDB file")->required();
    app.add_option("--grid", grid, "Grid name (default density)");
    app.add_option("--repeat", repeat, "Repetitions; the best is kept (default 3)")
        ->check(CLI::Range(1, 100));
    CLI11_PARSE(app, argc, argv);
    try {
        // The first load also initialises OpenVDB, which the check alone needs as well.
        const double load = bestSeconds(repeat, [&] { ears::loadVdbGrid(path, grid); });
        const double check = bestSeconds(repeat, [&] { ears::checkVdbFile(path, grid); });
        std::printf("%s: check %.3f s, whole load %.3f s (check %.1f %% of the load)\n",
                    path.c_str(), check, load, 100.0 * check / load);
    } catch (const ears::InputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    return 0;
}
