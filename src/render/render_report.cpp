#include "render/render_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/output_files.h"

namespace ears {

OutputPaths outputPathsFor(const std::string& requested) {
    if (requested.empty() || requested.back() == '/')
        throw InputError("output '" + requested +
                         "' is a folder; give a file name such as out/image.exr");
    std::error_code ec;
    if (std::filesystem::is_directory(requested, ec))
        throw InputError("output '" + requested +
                         "' is a folder; give a file name such as out/image.exr");
    if (std::filesystem::exists(requested, ec) && !std::filesystem::is_regular_file(requested, ec))
        throw InputError("output '" + requested +
                         "' exists and is not a regular file (a device such as /dev/null?); "
                         "the renderer writes <stem>.exr, .png and .json beside it");
    std::filesystem::path p(requested);
    if (p.extension() == ".exr" || p.extension() == ".png" || p.extension() == ".json")
        p.replace_extension("");
    OutputPaths out;
    out.exr = p.string() + ".exr";
    out.png = p.string() + ".png";
    out.json = p.string() + ".json";
    out.stem = p.string();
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
    const double pixels = std::max(1.0, double(film.width()) * film.height());
    return renderStatistics(film.width(), film.height(), double(minSpp), double(maxSpp),
                            double(total) / pixels, run, ctx);
}

namespace {
// What the RRS methods did at one kind of vertex; factors and costs are means over the
// vertices at which a method was consulted (1 and 0 when there were none).
// `totalCost`: the render's cost summed over its camera samples.
nlohmann::json kindStatistics(const VertexKindCounters& k, double cameraSamples, double totalCost) {
    const double n = double(k.vertices);
    nlohmann::json depths = nlohmann::json::array();
    for (int d = 0; d < VertexKindCounters::kDepths; ++d) {
        const double nd = double(k.depthVertices[size_t(d)]);
        depths.push_back({{"depth", d + 1},
                          {"vertices", k.depthVertices[size_t(d)]},
                          {"mean_factor", nd > 0 ? k.depthFactorSum[size_t(d)] / nd : 1.0}});
    }
    return {{"vertices", k.vertices},
            {"vertices_per_camera_sample", n / cameraSamples},
            {"mean_factor", n > 0 ? k.factorSum / n : 1.0},
            {"split_vertices", k.split},
            {"extra_branches", k.extraBranches},
            {"roulette_kills", k.killed},
            {"mean_cost", n > 0 ? k.costSum / n : 0.0},
            {"own_cost_per_camera_sample", k.ownCostSum / cameraSamples},
            {"cost_share", totalCost > 0 ? k.ownCostSum / totalCost : 0.0},
            {"light_samples_rouletted_per_camera_sample",
             double(k.lightSamplesRouletted) / cameraSamples},
            {"by_depth", depths}};
}
}  // namespace

nlohmann::json renderStatistics(int width, int height, double minSpp, double maxSpp, double meanSpp,
                                const RenderRun& run, const ReportContext& ctx) {
    const RenderCounters& c = run.counters;
    const double samples = std::max<double>(1.0, double(c.cameraSamples));
    const double seconds = std::max(1e-9, run.seconds);
    nlohmann::json j;
    j["scene"] = ctx.sceneFile;
    j["integrator"] = ctx.integrator;
    j["rrs"] = ctx.rrs;
    j["rrs_surface"] = ctx.rrsSurface.empty() ? ctx.rrs : ctx.rrsSurface;
    j["rrs_medium"] = ctx.rrsMedium.empty() ? ctx.rrs : ctx.rrsMedium;
    j["light_sampling"] = ctx.lightSampling;
    j["resolution"] = {width, height};
    j["spp"] = {{"min", minSpp}, {"max", maxSpp}, {"mean", meanSpp}};
    j["passes"] = run.passes;
    j["interrupted"] = run.interrupted;
    j["wall_seconds"] = run.seconds;
    j["threads"] = ctx.threads;
    j["seed"] = ctx.seed;
    j["camera_samples"] = c.cameraSamples;
    j["rays"] = {{"camera", c.cameraRays},
                 {"shadow", c.shadowRays},
                 {"continuation", c.continuationRays},
                 {"total", c.totalRays()}};
    j["rays_per_second"] = double(c.totalRays()) / seconds;
    // Segments (camera + continuation rays) per camera sample; with splitting this counts
    // every branch of the tree.
    j["mean_path_length"] = double(c.cameraRays + c.continuationRays) / samples;
    j["mean_cost_per_sample"] = run.costSum / samples;
    j["max_cost_per_sample"] = c.maxSampleCost;
    // Leaves of the splitting tree: every camera sample is one path, each split adds n - 1.
    j["paths_per_camera_sample"] = 1.0 + double(c.extraBranches()) / samples;
    j["scattering_vertices"] = c.scatteringVertices();
    j["split_vertices"] = c.splitVertices();
    j["roulette_killed_vertices"] = c.killedVertices();
    j["mean_primary_rrs_factor"] =
        c.primaryVertices() ? c.primarySplitSum() / double(c.primaryVertices()) : 1.0;
    j["rrs_by_kind"] = {
        {vertexKindName(VertexKind::Surface), kindStatistics(c.kinds[0], samples, run.costSum)},
        {vertexKindName(VertexKind::Medium), kindStatistics(c.kinds[1], samples, run.costSum)}};
    j["depth_cap_hits"] = c.depthCapHits;
    j["non_finite_samples"] = c.nonFiniteSamples;
    if (c.realScatterEvents || c.nullCollisions || c.majorantSteps || c.workBoundHits) {
        j["media"] = {{"real_scatter_events_per_sample", double(c.realScatterEvents) / samples},
                      {"null_collisions_per_sample", double(c.nullCollisions) / samples},
                      {"majorant_steps_per_sample", double(c.majorantSteps) / samples},
                      {"shadow_lookups_per_sample", double(c.shadowLookups) / samples},
                      {"scene_queries_skipped_per_sample", double(c.sceneQueriesSkipped) / samples},
                      {"work_bound_hits", c.workBoundHits}};
    }
    return j;
}

std::string FactorMap::name() const {
    return std::string(vertexKindName(kind)) + "_d" + std::to_string(depth);
}

std::string FactorMap::layerName() const {
    return std::string("rrs_factor_") + vertexKindName(kind) + "_depth" + std::to_string(depth);
}

Image falseColorFactors(const Image& factors) {
    Image out(factors.width(), factors.height());
    for (size_t i = 0; i < factors.pixels().size(); ++i) {
        const float q = factors.pixels()[i].r;
        // t in [-1, 1]: -1 strong roulette (q <= 1/8), +1 strong splitting (q >= 8).
        const float t = clampValue(std::log2(std::max(q, 1e-6f)) / 3.0f, -1.0f, 1.0f);
        Rgb c(1.0f);
        if (t < 0) c = Rgb(1.0f, 1.0f + 0.8f * t, 1.0f + 0.8f * t);  // towards red
        if (t > 0) c = Rgb(1.0f - 0.8f * t, 1.0f - 0.5f * t, 1.0f);  // towards blue
        out.pixels()[i] = c;
    }
    return out;
}

Image falseColorError(const Image& error) {
    // Control points of the ramp (linear RGB), evenly spaced in log10(error) from -4 to 1.
    static const Rgb kRamp[] = {Rgb(0.0f, 0.0f, 0.0f),    Rgb(0.12f, 0.02f, 0.30f),
                                Rgb(0.55f, 0.05f, 0.35f), Rgb(0.95f, 0.25f, 0.08f),
                                Rgb(1.0f, 0.65f, 0.05f),  Rgb(1.0f, 1.0f, 0.75f)};
    constexpr int kLast = int(sizeof(kRamp) / sizeof(kRamp[0])) - 1;
    Image out(error.width(), error.height());
    for (size_t i = 0; i < error.pixels().size(); ++i) {
        const float e = error.pixels()[i].r;
        const float t =
            std::isfinite(e)
                ? clampValue((std::log10(std::max(e, 1e-12f)) + 4.0f) / 5.0f, 0.0f, 1.0f)
                : 1.0f;
        const float x = t * float(kLast);
        const int k = std::min(int(x), kLast - 1);
        const float f = x - float(k);
        out.pixels()[i] = kRamp[k] * (1.0f - f) + kRamp[k + 1] * f;
    }
    return out;
}

void writeRenderOutputs(const OutputPaths& paths, const RenderImages& images,
                        const nlohmann::json& stats) {
    const std::filesystem::path dir = std::filesystem::path(paths.exr).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    std::vector<ImageLayer> layers;
    if (!images.albedo.empty()) layers.push_back({"albedo", &images.albedo});
    if (!images.normal.empty()) layers.push_back({"normal", &images.normal});
    if (!images.variance.empty()) layers.push_back({"variance", &images.variance});
    std::vector<std::string> factorNames;
    for (const FactorMap& map : images.factorMaps) factorNames.push_back(map.layerName());
    for (size_t i = 0; i < images.factorMaps.size(); ++i)
        layers.push_back({factorNames[i], &images.factorMaps[i].image});
    // All files under temporary names first, then renamed together: a failure (a full
    // disk) is reported and leaves the previous set of files as it was.
    OutputFileSet files;
    files.writeWith(paths.exr, [&](const std::string& temporary) {
        writeExr(temporary, images.color, layers);
    });
    files.write(paths.png, encodePng(images.color));
    for (const FactorMap& map : images.factorMaps)
        files.write(paths.stem + "_rrs_" + map.name() + ".png",
                    encodePng(falseColorFactors(map.image)));
    files.write(paths.json, stats.dump(2) + "\n");
    files.commit();
}

namespace {
// "; per vertex kind: surface ... vertices per camera sample, mean factor ..., ... split,
// ... killed, ... % of the cost; medium ..." when the render consulted a method at both
// kinds of vertex (nothing for surface-only renders).
std::string kindSummary(const nlohmann::json& stats) {
    if (!stats.contains("rrs_by_kind")) return "";
    const auto& kinds = stats["rrs_by_kind"];
    if (kinds["medium"]["vertices"].get<uint64_t>() == 0) return "";
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    const char* sep = "; per vertex kind: ";
    for (const char* kind : {"surface", "medium"}) {
        const auto& k = kinds[kind];
        s << sep << kind << " " << k["vertices_per_camera_sample"].get<double>()
          << " vertices per camera sample, mean factor " << k["mean_factor"].get<double>() << ", "
          << k["split_vertices"].get<uint64_t>() << " split, "
          << k["roulette_kills"].get<uint64_t>() << " killed, "
          << 100.0 * k["cost_share"].get<double>() << " % of the cost";
        sep = "; ";
    }
    return s.str();
}
}  // namespace

std::string renderSummary(const nlohmann::json& stats, const OutputPaths& paths) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    const auto& res = stats["resolution"];
    s << "Rendered " << stats["scene"].get<std::string>() << " at " << res[0].get<int>() << "x"
      << res[1].get<int>() << " with " << stats["spp"]["mean"].get<double>() << " spp in "
      << stats["wall_seconds"].get<double>() << " s (";
    if (stats.contains("processes")) s << stats["processes"]["ranks"].get<int>() << " MPI ranks x ";
    s << stats["threads"].get<int>() << " threads, integrator "
      << stats["integrator"].get<std::string>() << ", RRS " << stats["rrs"].get<std::string>()
      << "): " << stats["rays_per_second"].get<double>() / 1e6 << " M rays/s, "
      << double(stats["rays"]["total"].get<uint64_t>()) / 1e6 << " M rays ("
      << double(stats["rays"]["camera"].get<uint64_t>()) / 1e6 << " M camera, "
      << double(stats["rays"]["shadow"].get<uint64_t>()) / 1e6 << " M shadow, "
      << double(stats["rays"]["continuation"].get<uint64_t>()) / 1e6
      << " M continuation), mean path length " << stats["mean_path_length"].get<double>() << ", "
      << stats["paths_per_camera_sample"].get<double>()
      << " paths per camera sample, mean primary RRS factor "
      << stats["mean_primary_rrs_factor"].get<double>() << kindSummary(stats)
      << (stats["interrupted"].get<bool>()
              ? ". Interrupted: the image holds the samples rendered so far"
              : "")
      << ". Wrote " << paths.exr << ", " << paths.png << " and " << paths.json << ".";
    return s.str();
}

}  // namespace ears
