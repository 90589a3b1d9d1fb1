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
    std::string rrsSurface, rrsMedium;  // the method at each kind of vertex
    std::string lightSampling = "mis";
    int threads = 0;
    uint64_t seed = 0;
    bool writeVarianceLayer = false;
};

struct OutputPaths {
    std::string exr, png, json;
    std::string stem;  // for extra files: <stem>_rrs_surface_d1.png ...
};

// The mean RRS factor per pixel of one vertex kind at one depth (--rrs-maps).
struct FactorMap {
    VertexKind kind;
    int depth;  // 1, 2 or 3
    Image image;
    // "surface_d1", "medium_d3": <stem>_rrs_<name>.png
    std::string name() const;
    // "rrs_factor_surface_depth1": the EXR layer
    std::string layerName() const;
};

// What a render produced, ready to be written.
struct RenderImages {
    Image color;
    Image albedo, normal;  // empty unless requested
    Image variance;        // per-pixel variance of one sample; empty unless requested
    // Mean RRS factor at depths 1, 2, 3 of surface vertices, then (scenes with media) of
    // medium vertices; empty unless requested.
    std::vector<FactorMap> factorMaps;
};

// False colour of an RRS factor map: roulette (q < 1) towards red, splitting (q > 1)
// towards blue, q = 1 white; saturated at q = 1/8 and q = 8 (log scale).
Image falseColorFactors(const Image& factors);
// False colours of a per-pixel relative squared error (render/image_metrics.h) on a log
// scale: black at 1e-4 and below, through purple, red and orange, to pale yellow at 10 and
// above (a perceptually ordered ramp, readable in grey too).
Image falseColorError(const Image& error);

// Paths derived from the requested output (an .exr path or a stem).
OutputPaths outputPathsFor(const std::string& requested);

// `sppPerPixel` holds min, max and mean samples per pixel.
nlohmann::json renderStatistics(int width, int height, double minSpp, double maxSpp, double meanSpp,
                                const RenderRun& run, const ReportContext& ctx);
nlohmann::json renderStatistics(const Film& film, const RenderRun& run, const ReportContext& ctx);

// Writes the EXR (with whatever layers are present), the PNG preview, the factor maps and
// the statistics; creates the output folder if needed.
void writeRenderOutputs(const OutputPaths& paths, const RenderImages& images,
                        const nlohmann::json& stats);

std::string renderSummary(const nlohmann::json& stats, const OutputPaths& paths);

}  // namespace ears
