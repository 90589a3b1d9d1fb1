// What a finished render writes: the EXR (with optional layers), the PNG preview and the
// JSON statistics, and the one-paragraph summary printed to the terminal.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "render/film.h"
#include "render/render_loop.h"

namespace ears {

struct ReportContext {
    std::string sceneFile;
    std::string integrator;
    std::string rrs;
    int threads = 0;
    uint64_t seed = 0;
    bool writeVarianceLayer = false;
};

struct OutputPaths {
    std::string exr, png, json;
};

// Paths derived from the requested output (an .exr path or a stem).
OutputPaths outputPathsFor(const std::string& requested);

nlohmann::json renderStatistics(const Film& film, const RenderRun& run, const ReportContext& ctx);

// Writes the three files; creates the output folder if needed.
void writeRenderOutputs(const OutputPaths& paths, const Film& film, const nlohmann::json& stats,
                        bool varianceLayer);

std::string renderSummary(const nlohmann::json& stats, const OutputPaths& paths);

}  // namespace ears
