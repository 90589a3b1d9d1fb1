#include "render/method_comparison.h"

#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "render/image_metrics.h"
#include "rrs/policy_factory.h"
#include "scene/scene.h"

namespace ears {

std::string comparedMethodName(const ComparisonOptions& options, const std::string& method) {
    SessionOptions session = options.session;
    session.rrs = method;
    return canonicalRrsName(sessionRrsName(session, method));
}

void checkComparedMethods(const ComparisonOptions& options) {
    // --rrs-surface and --rrs-medium apply to every method: with both, or with one that
    // makes two methods the same pair, two rows would render the same thing, and the
    // second's files would replace the first's.
    std::vector<std::pair<std::string, std::string>> seen;  // (method, what it renders)
    for (const std::string& method : options.methods) {
        const std::string name = comparedMethodName(options, method);
        for (const auto& [other, otherName] : seen)
            if (otherName == name)
                throw InputError("compare: --methods " + other + " and " + method +
                                 " would both render " + name +
                                 (options.session.rrsSurface || options.session.rrsMedium
                                      ? " (--rrs-surface and --rrs-medium apply to every "
                                        "method; give per-kind pairs in --methods instead)"
                                      : "") +
                                 "; name each method once");
        seen.emplace_back(method, name);
    }
}

std::vector<ComparisonRow> compareMethods(const Scene& scene, const Image& reference,
                                          const ComparisonOptions& options,
                                          const std::atomic<bool>* cancel) {
    checkComparedMethods(options);
    std::vector<ComparisonRow> rows;
    for (const std::string& method : options.methods) {
        if (cancel && cancel->load()) break;
        SessionOptions session = options.session;
        session.rrs = method;
        std::vector<ComparisonRow::Point> points;
        if (!options.checkpoints.empty()) {
            session.checkpoints.seconds = options.checkpoints;
            session.checkpoints.callback = [&](const Checkpoint& c) {
                points.push_back(
                    {c.target, c.seconds, double(c.spp), relativeMse(c.image, reference)});
            };
        }
        logInfo("compare: rendering with " + method);
        SessionResult r = runRenderSession(scene, session, cancel);
        ComparisonRow row;
        row.method =
            r.stats["rrs"].get<std::string>();  // what rendered, with --rrs-surface/-medium
        row.seconds = r.run.seconds;
        row.spp = r.stats["spp"]["mean"].get<double>();
        row.raysPerSecond = r.stats["rays_per_second"].get<double>();
        row.meanCost = r.stats["mean_cost_per_sample"].get<double>();
        row.relMse = relativeMse(r.images.color, reference);
        row.mse = meanSquaredError(r.images.color, reference);
        row.checkpoints = points;
        rows.push_back(row);
        if (!options.outputStem.empty()) {
            // A per-kind pair "S/M" is written as "S+M": a file name has no slash.
            std::string fileName = row.method;
            for (char& c : fileName)
                if (c == '/') c = '+';
            OutputPaths paths = outputPathsFor(options.outputStem + "_" + fileName + ".exr");
            writeRenderOutputs(paths, r.images, r.stats);
            writePng(paths.stem + "_error.png",
                     falseColorError(relativeErrorImage(r.images.color, reference)));
        }
    }
    const std::string baseline = comparedMethodName(options, options.baseline);
    const ComparisonRow* base = rows.empty() ? nullptr : &rows.front();
    for (const ComparisonRow& r : rows)
        if (r.method == baseline) base = &r;
    if (base) {
        const double baseWork = base->relMse * base->seconds;
        for (ComparisonRow& r : rows) {
            const double work = r.relMse * r.seconds;
            r.speedup = work > 0 ? baseWork / work : 0.0;
        }
    }
    return rows;
}

std::string comparisonTable(const std::vector<ComparisonRow>& rows) {
    std::ostringstream s;
    char line[200];
    std::snprintf(line, sizeof line, "%-18s %9s %8s %10s %10s %12s %9s\n", "method", "seconds",
                  "spp", "Mrays/s", "rays/spl", "relMSE", "speed-up");
    s << line;
    for (const ComparisonRow& r : rows) {
        std::snprintf(line, sizeof line, "%-18s %9.2f %8.1f %10.3f %10.3f %12.5g %8.2fx\n",
                      r.method.c_str(), r.seconds, r.spp, r.raysPerSecond / 1e6, r.meanCost,
                      r.relMse, r.speedup);
        s << line;
    }
    return s.str();
}

std::string comparisonCsv(const std::vector<ComparisonRow>& rows) {
    std::ostringstream s;
    s << "method,seconds,spp,rays_per_second,rays_per_sample,relmse,mse,speedup\n";
    for (const ComparisonRow& r : rows)
        s << r.method << "," << r.seconds << "," << r.spp << "," << r.raysPerSecond << ","
          << r.meanCost << "," << r.relMse << "," << r.mse << "," << r.speedup << "\n";
    return s.str();
}

namespace {
nlohmann::json checkpointsJson(const std::vector<ComparisonRow::Point>& points) {
    nlohmann::json arr = nlohmann::json::array();
    for (const ComparisonRow::Point& p : points)
        arr.push_back(
            {{"target", p.target}, {"seconds", p.seconds}, {"spp", p.spp}, {"relmse", p.relMse}});
    return arr;
}
}  // namespace

nlohmann::json comparisonJson(const std::vector<ComparisonRow>& rows) {
    nlohmann::json arr = nlohmann::json::array();
    for (const ComparisonRow& r : rows)
        arr.push_back({{"method", r.method},
                       {"seconds", r.seconds},
                       {"spp", r.spp},
                       {"rays_per_second", r.raysPerSecond},
                       {"rays_per_sample", r.meanCost},
                       {"relmse", r.relMse},
                       {"mse", r.mse},
                       {"checkpoints", checkpointsJson(r.checkpoints)},
                       {"speedup", r.speedup}});
    return arr;
}

}  // namespace ears
