// Throughput benchmark: the raw Embree rate for random incoherent rays against the
// renderer's total rays/s (classic RR, NEE on) on the same scene, the same threads and in
// the same run. Usage: throughput_bench [scene.xml] [--seconds S] [--spp N]
// Prints a JSON object; docs/performance.md records the figures.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/log.h"
#include "core/rng.h"
#include "core/warp.h"
#include "render/render_session.h"
#include "scene/loader.h"
#include "scene/scene.h"

using namespace ears;

namespace {

// Rays with origins uniform in the scene bounds and directions uniform on the sphere:
// as incoherent as secondary rays get. Traced in parallel with rtcIntersect1 (closest
// hit) and rtcOccluded1 (any hit), as the renderer does.
struct RawRates {
    double intersectPerSecond = 0;
    double occludedPerSecond = 0;
};

RawRates rawEmbreeRates(const Scene& scene, size_t rayCount) {
    const Bounds3 b = scene.bounds();
    std::vector<RTCRayHit> rays(rayCount);
    Pcg32 rng(1, 2);
    for (RTCRayHit& rh : rays) {
        const Vec3 o = b.lo + b.extent() * Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        const Vec3 d = squareToUniformSphere(rng.next2D());
        rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
        rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
        rh.ray.tnear = 0, rh.ray.tfar = kInfinity, rh.ray.mask = ~0u, rh.ray.flags = 0,
        rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    }
    RawRates rates;
    for (int kind = 0; kind < 2; ++kind) {
        std::vector<RTCRayHit> work = rays;
        const auto start = std::chrono::steady_clock::now();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, work.size(), 4096),
                          [&](const tbb::blocked_range<size_t>& r) {
                              RTCIntersectContext ctx;
                              rtcInitIntersectContext(&ctx);
                              for (size_t i = r.begin(); i != r.end(); ++i) {
                                  if (kind == 0)
                                      rtcIntersect1(scene.embreeScene(), &ctx, &work[i]);
                                  else
                                      rtcOccluded1(scene.embreeScene(), &ctx, &work[i].ray);
                              }
                          });
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        (kind == 0 ? rates.intersectPerSecond : rates.occludedPerSecond) = double(work.size()) / s;
    }
    return rates;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Raw Embree ray rate vs renderer rays/s"};
    std::string scenePath = std::string(EARS_BENCH_SHARED_DIR) + "/scenes/ears-cbox/cbox.xml";
    if (!std::filesystem::exists(scenePath))
        scenePath = std::string(EARS_BENCH_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    int spp = 16, threads = 0, res = 256;
    size_t rawRays = 4000000;
    app.add_option("scene", scenePath,
                   "Scene file (default: the EARS Cornell box, else the default scene)");
    app.add_option("--spp", spp, "Samples per pixel of the renderer run");
    app.add_option("--res", res, "Film resolution override (square)");
    app.add_option("--raw-rays", rawRays, "Number of random rays for the raw rate");
    app.add_option("--threads", threads, "Threads (default all)");
    CLI11_PARSE(app, argc, argv);
    const int nThreads = threads > 0 ? threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(nThreads));
    setLogQuiet(true);
    auto scene = loadScene(scenePath);
    scene->film.width = scene->film.height = res;
    scene->film.cropWidth = scene->film.cropHeight = 0;

    const RawRates raw = rawEmbreeRates(*scene, rawRays);
    SessionOptions options;
    options.spp = spp;
    options.rrs = "classic";
    options.threads = nThreads;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    const double rendererRate = r.stats["rays_per_second"].get<double>();
    nlohmann::json out;
    out["scene"] = scenePath;
    out["threads"] = nThreads;
    out["resolution"] = res;
    out["spp"] = spp;
    out["raw_intersect_rays_per_second"] = raw.intersectPerSecond;
    out["raw_occluded_rays_per_second"] = raw.occludedPerSecond;
    out["renderer_rays_per_second"] = rendererRate;
    out["renderer_over_raw_intersect"] = rendererRate / raw.intersectPerSecond;
    out["renderer_stats"] = r.stats;
    std::cout << out.dump(2) << std::endl;
    return 0;
}
