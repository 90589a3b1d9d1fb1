// Density lookups per second and memory of the three ways to hold a grid: the dense array
// (.vol files), the sparse brick grid (what OpenVDB files load into) and OpenVDB's own tree
// sampled through a ValueAccessor and BoxSampler (what the issue allowed instead of
// bricks). All three hold the procedural cloud of `ears generate-cloud`, and all sample
// the same points: uniformly in the box (incoherent) and along rays at steps of 0.7 voxel
// (coherent, as tracking does). Single-threaded; the variants alternate, best of --repeat.
// Also times the majorant walk (segments of random rays) with the dense MajorantGrid and
// the sparse grid's HierarchicalMajorants. Usage:
//   grid_lookup_bench [--resolution 256] [--clouds 1] [--lookups 20000000] [--repeat 3]
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/procedural_cloud.h"
#include "media/sparse_grid.h"

using namespace ears;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <class F>
double lookupsPerSecond(const std::vector<Vec3>& points, F&& lookup, double& checksum) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0;
    for (const Vec3& p : points) sum += lookup(p);
    const double s = secondsSince(start);
    checksum = sum;
    return double(points.size()) / s;
}

HeterogeneousMedium mediumOf(GridField field) {
    HeterogeneousMediumDesc desc;
    desc.density = std::move(field);
    desc.phase = std::make_shared<IsotropicPhase>();
    return HeterogeneousMedium(std::move(desc));
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Grid lookups per second: dense, sparse bricks, OpenVDB accessor"};
    int resolution = 256, repeat = 3, clouds = 1;
    double lookups = 2e7;
    app.add_option("--resolution", resolution, "Cloud voxels along x (as generate-cloud)");
    app.add_option("--lookups", lookups, "Lookups per variant and pattern");
    app.add_option("--repeat", repeat, "Rounds (best kept)");
    app.add_option("--clouds", clouds, "1: the single cloud; more: a sparse cloudscape");
    CLI11_PARSE(app, argc, argv);

    CloudParams params;
    params.resolution = resolution;
    params.clouds = clouds;
    const auto dense = std::make_shared<const DenseGrid>(makeCloudDensity(params));
    const auto sparse = std::make_shared<const SparseGrid>(SparseGrid::fromDense(*dense));
    openvdb::initialize();
    auto vdb = openvdb::FloatGrid::create(0.0f);
    {
        auto acc = vdb->getAccessor();
        for (int z = 0; z < dense->nz(); ++z)
            for (int y = 0; y < dense->ny(); ++y)
                for (int x = 0; x < dense->nx(); ++x)
                    if (const float v = dense->voxel(x, y, z).r; v != 0.0f)
                        acc.setValue(openvdb::Coord(x, y, z), v);
    }
    const int n[3] = {dense->nx(), dense->ny(), dense->nz()};
    std::printf("cloud %dx%dx%d voxels, %zu non-zero (%.1f %%)\n", n[0], n[1], n[2],
                sparse->nonZeroVoxels(),
                100.0 * double(sparse->nonZeroVoxels()) / double(dense->voxelCount()));
    std::printf("memory: dense %.1f MiB, sparse bricks %.1f MiB, OpenVDB tree %.1f MiB\n",
                double(dense->voxelCount()) * 4 / (1 << 20),
                double(sparse->memoryBytes()) / (1 << 20), double(vdb->memUsage()) / (1 << 20));

    // The sample points, in index coordinates.
    Pcg32 rng(17, 3);
    const size_t count = size_t(lookups);
    std::vector<Vec3> uniform(count), marched;
    for (Vec3& p : uniform)
        p = Vec3(rng.nextFloat() * float(n[0] - 1), rng.nextFloat() * float(n[1] - 1),
                 rng.nextFloat() * float(n[2] - 1));
    marched.reserve(count);
    while (marched.size() < count) {
        Vec3 p(rng.nextFloat() * float(n[0] - 1), rng.nextFloat() * float(n[1] - 1),
               rng.nextFloat() * float(n[2] - 1));
        const Vec3 d = squareToUniformSphere(rng.next2D()) * 0.7f;
        for (int k = 0; k < 400 && marched.size() < count; ++k, p = p + d) {
            if (p.x < 0 || p.y < 0 || p.z < 0 || p.x > float(n[0] - 1) || p.y > float(n[1] - 1) ||
                p.z > float(n[2] - 1))
                break;
            marched.push_back(p);
        }
    }

    const auto vdbAccessor = vdb->getConstAccessor();
    const openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>
        sampler(vdbAccessor, vdb->transform());
    const char* names[3] = {"dense", "sparse bricks", "OpenVDB accessor"};
    const char* patterns[2] = {"uniform", "along rays"};
    double best[2][3] = {}, sums[2][3] = {};
    for (int r = 0; r < repeat; ++r)
        for (int pattern = 0; pattern < 2; ++pattern) {
            const std::vector<Vec3>& pts = pattern == 0 ? uniform : marched;
            const double rates[3] = {
                lookupsPerSecond(
                    pts, [&](const Vec3& p) { return dense->lookup(p).r; }, sums[pattern][0]),
                lookupsPerSecond(
                    pts, [&](const Vec3& p) { return sparse->lookup(p); }, sums[pattern][1]),
                lookupsPerSecond(
                    pts,
                    [&](const Vec3& p) { return sampler.isSample(openvdb::Vec3d(p.x, p.y, p.z)); },
                    sums[pattern][2])};
            for (int v = 0; v < 3; ++v) best[pattern][v] = std::max(best[pattern][v], rates[v]);
        }
    for (int pattern = 0; pattern < 2; ++pattern) {
        std::printf("%s lookups (M/s):", patterns[pattern]);
        for (int v = 0; v < 3; ++v) std::printf("  %s %.1f", names[v], best[pattern][v] / 1e6);
        std::printf("   sparse/dense %.2f, sparse/OpenVDB %.2f\n",
                    best[pattern][1] / best[pattern][0], best[pattern][1] / best[pattern][2]);
        // The same sums show that the three hold the same field.
        std::printf("  checksums: %.6g %.6g %.6g\n", sums[pattern][0], sums[pattern][1],
                    sums[pattern][2]);
    }

    // Majorant walks over random rays through the cloud's box (placed in the unit cube).
    const HeterogeneousMedium denseMedium =
        mediumOf(GridField(dense, Transform(), SampleLayout::NodeCentred));
    const HeterogeneousMedium sparseMedium =
        mediumOf(GridField(sparse, Transform(), SampleLayout::NodeCentred));
    std::vector<Ray> rays(200000);
    for (Ray& ray : rays)
        ray = Ray{Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 1.2f - Vec3(0.1f),
                  squareToUniformSphere(rng.next2D())};
    const HeterogeneousMedium* media[2] = {&denseMedium, &sparseMedium};
    double walkBest[2] = {0, 0}, segments[2] = {0, 0}, zeroLength[2] = {0, 0};
    for (int r = 0; r < repeat; ++r)
        for (int m = 0; m < 2; ++m) {
            const auto start = std::chrono::steady_clock::now();
            size_t segs = 0;
            double empty = 0;
            for (const Ray& ray : rays) {
                MajorantIterator it = media[m]->majorants(ray, 0.0f, 4.0f);
                MajorantSegment seg;
                while (it.next(seg)) {
                    ++segs;
                    if (seg.sigmaMaj.isBlack()) empty += seg.tMax - seg.tMin;
                }
            }
            walkBest[m] = std::max(walkBest[m], double(rays.size()) / secondsSince(start));
            segments[m] = double(segs) / double(rays.size());
            zeroLength[m] = empty / double(rays.size());
        }
    std::printf(
        "majorant walk: dense grid (%dx%dx%d cells) %.2f M rays/s, %.1f segments/ray, "
        "%.3f empty length/ray; hierarchical (%d-voxel cells) %.2f M rays/s, %.1f "
        "segments/ray, %.3f empty length/ray\n",
        denseMedium.majorantGrid().res(0), denseMedium.majorantGrid().res(1),
        denseMedium.majorantGrid().res(2), walkBest[0] / 1e6, segments[0], zeroLength[0],
        sparseMedium.hierarchicalMajorants().cellVoxels(), walkBest[1] / 1e6, segments[1],
        zeroLength[1]);
    return 0;
}
