#include "render/render_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ears {

OutputPaths outputPathsFor(const std::string& requested) {
    std::filesystem::path p(requested);
    if (p.extension() == ".exr" || p.extension() == ".png" || p.extension() == ".json")
        p.replace_extension("");
    OutputPaths out;
    out.exr = p.string() + ".exr";
    out.png = p.string() + ".png";
    out.json = p.string() + ".json";
    return out;
}

nlohmann::json renderStatistics(const Film& film, const RenderRun& run, const ReportContext& ctx) {
    uint64_t minSpp = UINT64_MAX, maxSpp = 0, total = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const uint64_t n = film.sampleCount(x, y);
            minSpp = std::min(minSpp, n);
            maxSpp = std::max(maxSpp, n);
            total += n;
        }
    const RenderCounters& c = run.counters;
    const double samples = std::max<double>(1.0, double(c.cameraSamples));
    const double seconds = std::max(1e-9, run.seconds);
    nlohmann::json j;
    j["scene"] = ctx.sceneFile;
    j["integrator"] = ctx.integrator;
    j["rrs"] = ctx.rrs;
    j["resolution"] = {film.width(), film.height()};
    j["spp"] = {{"min", minSpp}, {"max", maxSpp},
                {"mean", double(total) / std::max(1.0, double(film.width()) * film.height())}};
    j["passes"] = run.passes;
    j["interrupted"] = run.interrupted;
    j["wall_seconds"] = run.seconds;
    j["threads"] = ctx.threads;
    j["seed"] = ctx.seed;
    j["camera_samples"] = c.cameraSamples;
    j["rays"] = {{"camera", c.cameraRays}, {"shadow", c.shadowRays},
                 {"continuation", c.continuationRays}, {"total", c.totalRays()}};
    j["rays_per_second"] = double(c.totalRays()) / seconds;
    // Segments (camera + continuation rays) per camera sample; with splitting this counts
    // every branch of the tree.
    j["mean_path_length"] = double(c.cameraRays + c.continuationRays) / samples;
    j["mean_cost_per_sample"] = run.costSum / samples;
    j["scattering_vertices"] = c.scatteringVertices;
    j["split_vertices"] = c.splitVertices;
    j["roulette_killed_vertices"] = c.killedVertices;
    j["mean_primary_rrs_factor"] =
        c.primaryVertices ? c.primarySplitSum / double(c.primaryVertices) : 1.0;
    j["depth_cap_hits"] = c.depthCapHits;
    j["non_finite_samples"] = c.nonFiniteSamples;
    if (c.realScatterEvents || c.nullCollisions || c.majorantSteps || c.workBoundHits) {
        j["media"] = {{"real_scatter_events_per_sample", double(c.realScatterEvents) / samples},
                      {"null_collisions_per_sample", double(c.nullCollisions) / samples},
                      {"majorant_steps_per_sample", double(c.majorantSteps) / samples},
                      {"work_bound_hits", c.workBoundHits}};
    }
    return j;
}

void writeRenderOutputs(const OutputPaths& paths, const Film& film, const nlohmann::json& stats,
                        bool varianceLayer) {
    const std::filesystem::path dir = std::filesystem::path(paths.exr).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    const Image mean = film.mean();
    Image variance, albedo, normal;
    std::vector<ImageLayer> layers;
    if (film.hasAuxiliary()) {
        albedo = film.albedo();
        normal = film.normal();
        layers.push_back({"albedo", &albedo});
        layers.push_back({"normal", &normal});
    }
    if (varianceLayer) {
        variance = film.sampleVariance();
        layers.push_back({"variance", &variance});
    }
    writeExr(paths.exr, mean, layers);
    writePng(paths.png, mean);
    std::ofstream json(paths.json);
    json << stats.dump(2) << "\n";
    if (!json) throw std::runtime_error(paths.json + ": cannot write statistics");
}

std::string renderSummary(const nlohmann::json& stats, const OutputPaths& paths) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    const auto& res = stats["resolution"];
    s << "Rendered " << stats["scene"].get<std::string>() << " at " << res[0].get<int>() << "x"
      << res[1].get<int>() << " with " << stats["spp"]["mean"].get<double>() << " spp in "
      << stats["wall_seconds"].get<double>() << " s (" << stats["threads"].get<int>()
      << " threads, integrator " << stats["integrator"].get<std::string>() << ", RRS "
      << stats["rrs"].get<std::string>() << "): "
      << stats["rays_per_second"].get<double>() / 1e6 << " M rays/s, "
      << double(stats["rays"]["total"].get<uint64_t>()) / 1e6 << " M rays ("
      << double(stats["rays"]["camera"].get<uint64_t>()) / 1e6 << " M camera, "
      << double(stats["rays"]["shadow"].get<uint64_t>()) / 1e6 << " M shadow, "
      << double(stats["rays"]["continuation"].get<uint64_t>()) / 1e6
      << " M continuation), mean path length " << stats["mean_path_length"].get<double>()
      << (stats["interrupted"].get<bool>() ? ". Interrupted: the image holds the samples rendered so far" : "")
      << ". Wrote " << paths.exr << ", " << paths.png << " and " << paths.json << ".";
    return s.str();
}

}  // namespace ears
