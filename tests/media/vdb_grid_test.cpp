// OpenVDB grids written by the test itself: a constant-density sphere loads with the
// file's transform, and every transmittance estimator is unbiased through it. Also the
// error cases. (The only test file that includes OpenVDB headers.)
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/warp.h"
#include "media/heterogeneous_medium.h"
#include "media/reference_tracking.h"
#include "media/vdb_grid.h"
#include "media/volume_grid.h"
#include "media_test_util.h"

namespace ears {
namespace {

const Vec3 kCentre(1.0f, 2.0f, 3.0f);
constexpr float kRadius = 0.5f, kVoxel = 0.05f, kDensity = 3.0f;

std::string tempPath(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return (std::filesystem::temp_directory_path() /
            ("ears_media_" + std::string(info->name()) + "_" + name))
        .string();
}

openvdb::math::Transform::Ptr sphereTransform() {
    auto xform = openvdb::math::Transform::createLinearTransform(kVoxel);
    xform->postTranslate(openvdb::Vec3d(kCentre.x, kCentre.y, kCentre.z));
    return xform;
}

// A sphere of constant density `value` around kCentre, voxel centres at the index points.
void writeSphere(const std::string& path, const std::string& gridName, float value) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName(gridName);
    grid->setTransform(sphereTransform());
    auto acc = grid->getAccessor();
    const int n = int(std::ceil(kRadius / kVoxel)) + 1;
    for (int k = -n; k <= n; ++k)
        for (int j = -n; j <= n; ++j)
            for (int i = -n; i <= n; ++i)
                if (std::sqrt(float(i * i + j * j + k * k)) * kVoxel <= kRadius)
                    acc.setValue(openvdb::Coord(i, j, k), value);
    openvdb::io::File(path).write({grid});
}

TEST(VdbGrid, ConstantSphereLoadsWithTheFileTransform) {
    const std::string path = tempPath("sphere.vdb");
    writeSphere(path, "density", kDensity);
    const VdbGrid g = loadVdbGrid(path);
    std::remove(path.c_str());
    const auto vol = VolumeGrid::makeVdb(g.grid, g.unitToWorld, path);
    const GridField field = vol->place(Transform(), false);
    EXPECT_NEAR(g.voxelSize, kVoxel, 1e-6f);
    EXPECT_FLOAT_EQ(field.eval(kCentre).r, kDensity);
    EXPECT_FLOAT_EQ(field.eval(kCentre + Vec3(0.3f, -0.2f, 0.1f)).r, kDensity);
    EXPECT_FLOAT_EQ(field.eval(kCentre + Vec3(0.7f, 0, 0)).r, 0.0f);
    EXPECT_FLOAT_EQ(field.eval(Vec3(0.0f)).r, 0.0f);
    const Bounds3 b = field.worldBounds();
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(b.lo[a], kCentre[a] - kRadius - kVoxel, 1.01f * kVoxel);
        EXPECT_NEAR(b.hi[a], kCentre[a] + kRadius + kVoxel, 1.01f * kVoxel);
    }
    // The volume's / shape's to_world compose on top of the file's transform.
    const GridField moved = vol->place(Transform::translate(Vec3(5, 0, 0)), false);
    EXPECT_FLOAT_EQ(moved.eval(kCentre + Vec3(5, 0, 0)).r, kDensity);
    EXPECT_FLOAT_EQ(moved.eval(kCentre).r, 0.0f);
}

TEST(VdbGrid, TransmittanceEstimatorsAreUnbiasedThroughTheSphere) {
    const std::string path = tempPath("sphere.vdb");
    writeSphere(path, "density", kDensity);
    const VdbGrid g = loadVdbGrid(path);
    std::remove(path.c_str());
    HeterogeneousMediumDesc desc;
    desc.density = VolumeGrid::makeVdb(g.grid, g.unitToWorld, path)->place(Transform(), false);
    desc.scale = 1.0f;
    desc.albedo = GridField::constant(Rgb(0.8f, 0.5f, 0.2f));
    desc.phase = std::make_shared<IsotropicPhase>();
    const HeterogeneousMedium medium(std::move(desc));
    Pcg32 rng(51, 3);
    for (int r = 0; r < 3; ++r) {
        // Rays through the sphere at different impact parameters.
        const Vec3 d = squareToUniformSphere(rng.next2D());
        const Vec3 offset = normalize(cross(d, Vec3(0.3f, 0.5f, 0.8f))) * (0.15f * float(r));
        const Ray ray{kCentre + offset - d * 1.0f, d};
        const float tMax = 2.0f;
        // Reference optical depth by fine midpoint quadrature of the medium's own lookups.
        const int steps = 40000;
        double tau = 0;
        for (int i = 0; i < steps; ++i)
            tau += medium.at(ray.at((float(i) + 0.5f) * tMax / float(steps))).sigmaT().r;
        tau *= double(tMax) / steps;
        // ... which is the analytic chord length times the density, up to the filter's
        // blur of the boundary over about a voxel.
        const double chord = 2 * std::sqrt(std::max(0.0f, sqr(kRadius) - lengthSquared(offset)));
        EXPECT_NEAR(tau, kDensity * chord, kDensity * 2 * kVoxel);
        const double truth = std::exp(-tau);
        std::vector<double> ratio, residual, spectral;
        TrackingWork work;
        for (int i = 0; i < 20000; ++i) {
            ratio.push_back(ratioTrackingTransmittance(medium, ray, 0, tMax, rng, work).r);
            residual.push_back(residualRatioTransmittance(medium, ray, 0, tMax, rng, work).r);
            const SpectralTransmittance st =
                spectralMisTransmittance(medium, ray, 0, tMax, i % 3, rng, work);
            spectral.push_back(st.Tray.isBlack() ? 0.0 : st.Tray.r / st.rL.average());
        }
        const std::string what = "impact " + std::to_string(0.15f * float(r));
        test::expectUnbiased(ratio, truth, "ratio tracking " + what);
        test::expectUnbiased(residual, truth, "residual ratio tracking " + what);
        test::expectUnbiased(spectral, truth, "spectral MIS " + what);
        EXPECT_FALSE(work.limitHit);
    }
}

TEST(VdbGrid, WriteRoundTrip) {
    std::vector<float> data(6 * 5 * 4, 0.0f);
    for (size_t i = 0; i < data.size(); i += 3) data[i] = 0.5f + float(i);
    const DenseGrid grid(6, 5, 4, 1, data);
    const std::string path = tempPath("written.vdb");
    writeVdbGrid(path, grid, 0.25f, Vec3(-1, 0, 2), "smoke");
    const VdbGrid g = loadVdbGrid(path, "smoke");
    std::remove(path.c_str());
    const GridField f = VolumeGrid::makeVdb(g.grid, g.unitToWorld, path)->place(Transform(), false);
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 6; ++x)
                ASSERT_NEAR(
                    f.eval(Vec3(-1 + 0.25f * float(x), 0.25f * float(y), 2 + 0.25f * float(z))).r,
                    grid.voxel(x, y, z).r, 1e-4f)
                    << x << " " << y << " " << z;
}

// Loading `grid` from `path` fails with a message naming the file and holding every needle.
void expectVdbError(const std::string& path, const std::string& grid,
                    const std::vector<std::string>& needles) {
    try {
        loadVdbGrid(path, grid);
        ADD_FAILURE() << "no error for " << path << " grid " << grid;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        for (const std::string& needle : needles)
            EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
}

void expectVdbError(const std::string& path, const std::string& grid, const std::string& needle) {
    expectVdbError(path, grid, std::vector<std::string>{needle});
}

// The bytes of a valid file holding the sphere as grid 'density'.
std::string sphereFileBytes() {
    const std::string full = tempPath("full.vdb");
    writeSphere(full, "density", 2.0f);
    std::ifstream in(full, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(full.c_str());
    return bytes;
}

TEST(VdbGrid, TruncatedFilesAreRefusedBeforeOpenVdbReadsThem) {
    const std::string bytes = sphereFileBytes();
    ASSERT_GT(bytes.size(), 1000u);
    const std::string cut = tempPath("cut.vdb");
    for (const size_t length : {size_t(0), size_t(7), size_t(30), size_t(60), size_t(70),
                                size_t(100), size_t(130), bytes.size() / 2, bytes.size() - 1}) {
        std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(length));
        expectVdbError(cut, "density", "not a valid OpenVDB file");
    }
    std::remove(cut.c_str());
}

// A count of 2^32 - 1 written over the root node's counts, which follow the grid's
// transform (its map name, then 144 bytes of a UniformScaleTranslateMap, a buffer count and
// the background value): the file is refused at once. OpenVDB itself would loop over the
// count reading past the end of the file (2^32 tiles took 7 minutes; a fuzz finding) or
// allocate a node per child. Every offset of the 40 bytes around the counts is tried; each
// result must be a clean load or a clean refusal, and the counts themselves a refusal.
TEST(VdbGrid, HugeRootCountsAreRefusedBeforeOpenVdbLoopsOverThem) {
    const std::string bytes = sphereFileBytes();
    const std::string map = "UniformScaleTranslateMap";
    const size_t mapAt = bytes.find(map);
    ASSERT_NE(mapAt, std::string::npos);
    const size_t counts = mapAt + map.size() + 144 + 4 + 4;  // tiles, then children
    ASSERT_LT(counts + 32, bytes.size());
    const std::string bad = tempPath("bad.vdb");
    const auto loadsWith = [&](size_t at) {
        std::string b = bytes;
        for (int i = 0; i < 4; ++i) b[at + size_t(i)] = char(0xFF);
        std::ofstream(bad, std::ios::binary).write(b.data(), std::streamsize(b.size()));
        try {
            loadVdbGrid(bad);
            return true;
        } catch (const InputError&) {
            return false;
        }
    };
    EXPECT_FALSE(loadsWith(counts)) << "tile count";
    EXPECT_FALSE(loadsWith(counts + 4)) << "child count";
    for (size_t at = counts - 12; at < counts + 28; ++at) (void)loadsWith(at);
    std::remove(bad.c_str());
}

// Headers that OpenVDB would read without bounds (fuzz findings: such files of 1-10 KB made
// it allocate up to 11 GB and run for up to a minute before failing): a file written as a
// stream has no grid offsets and OpenVDB reads every grid at open, a format older than 220
// has another layout, and a malformed UUID fails OpenVDB's stream, which then reads
// uninitialised counts; a metadata value of a fixed-size type whose size field says
// otherwise is read by OpenVDB at the type's size, so the two readings part. Each is
// refused by the check, naming what is wrong. The header is
// the magic number (8 bytes), the version (4), the library version (8), the offsets flag
// (1) and the UUID (36).
TEST(VdbGrid, HeadersAndMetadataThatOpenVdbWouldMisreadAreRefused) {
    const std::string bytes = sphereFileBytes();
    const std::string bad = tempPath("header.vdb");
    const auto write = [&](const std::string& b) {
        std::ofstream(bad, std::ios::binary).write(b.data(), std::streamsize(b.size()));
    };
    std::string streamed = bytes;
    streamed[20] = 0;
    write(streamed);
    expectVdbError(bad, "density", "written as a stream");
    for (const uint32_t old : {0u, 215u, 219u}) {
        std::string b = bytes;
        std::memcpy(b.data() + 8, &old, 4);
        write(b);
        expectVdbError(bad, "density", {"format version " + std::to_string(old), "older"});
    }
    for (const size_t at : {size_t(21), size_t(29), size_t(56)}) {
        std::string b = bytes;
        b[at] = 'g';  // not a hex digit, nor (at 29) the dash OpenVDB expects
        write(b);
        expectVdbError(bad, "density", "malformed file UUID");
    }
    // The grid's bounding-box metadata: its name, type "vec3i", then a size of 12.
    const std::string vec3i = std::string("\x05\0\0\0vec3i", 9);
    const size_t typeAt = bytes.find(vec3i);
    ASSERT_NE(typeAt, std::string::npos);
    std::string sized = bytes;
    const uint32_t wrongSize = 152;
    std::memcpy(sized.data() + typeAt + vec3i.size(), &wrongSize, 4);
    write(sized);
    expectVdbError(bad, "density", "vec3i declaring 152 bytes instead of 12");
    write(bytes);
    EXPECT_NO_THROW(loadVdbGrid(bad));  // the unmodified file still loads
    std::remove(bad.c_str());
}

// OpenVDB's delayed-load metadata (written with every grid) holds a leaf count and
// Blosc-compressed arrays whose sizes OpenVDB allocates and decompresses by unchecked. A
// grid of 600 leaves is written (its mask array then compressed), loaded, and then its
// leaf count and the Blosc header's uncompressed size are each corrupted: both refused.
TEST(VdbGrid, CorruptDelayedLoadMetadataIsRefused) {
    openvdb::initialize();
    const std::string path = tempPath("delayed.vdb");
    {
        auto g = openvdb::FloatGrid::create(0.0f);
        g->setName("density");
        for (int i = 0; i < 600; ++i) g->tree().setValue(openvdb::Coord(8 * i, 0, 0), 1.0f);
        openvdb::io::File(path).write({g});
    }
    ASSERT_NO_THROW(loadVdbGrid(path));
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const std::string type = "__delayedload";
    const size_t at = bytes.find(type);
    ASSERT_NE(at, std::string::npos);
    // The value's size, the leaf count, the mask's stored size, then the Blosc header.
    const size_t leaves = at + type.size() + 4, stored = leaves + 4, blosc = stored + 4;
    uint32_t count = 0, maskBytes = 0;
    std::memcpy(&count, bytes.data() + leaves, 4);
    std::memcpy(&maskBytes, bytes.data() + stored, 4);
    ASSERT_EQ(count, 600u);
    ASSERT_GT(maskBytes, 0u) << "the mask was expected to be Blosc-compressed";
    const auto refusedWith = [&](size_t offset, uint32_t value, const std::string& needle) {
        std::string b = bytes;
        std::memcpy(b.data() + offset, &value, 4);
        std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
        expectVdbError(path, "density", needle);
    };
    refusedWith(leaves, 0xFFFFFF00u, "more leaves than the file has bytes");
    refusedWith(blosc + 4, 0x7FFFFFF0u, "Blosc block whose sizes disagree");
    refusedWith(blosc + 12, maskBytes + 100, "Blosc block whose sizes disagree");
    std::remove(path.c_str());
}

// A file holding the grid `name` (one leaf, all 512 voxels active at 1..512, so that its
// values are one Blosc chunk of 2048 bytes) and, when `instanceName` is given, a second grid
// of that name sharing its tree (which OpenVDB writes as an instance: no tree of its own).
std::string oneLeafFileBytes(const std::string& path, const std::string& name,
                             const std::string& instanceName = "") {
    openvdb::initialize();
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName(name);
    for (int i = 0; i < 512; ++i)
        g->tree().setValue(openvdb::Coord(i % 8, i / 8 % 8, i / 64), float(i + 1));
    openvdb::GridPtrVec grids{g};
    if (!instanceName.empty()) {
        openvdb::GridBase::Ptr instance = g->copyGrid();  // shares the tree
        instance->setName(instanceName);
        grids.push_back(instance);
    }
    openvdb::io::File(path).write(grids);
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Where the leaf's chunk starts: a 64-bit size n followed by a Blosc header whose
// uncompressed size is 2048 and whose compressed size is n.
size_t leafChunkAt(const std::string& bytes) {
    for (size_t p = 0; p + 24 <= bytes.size(); ++p) {
        int64_t n = 0;
        uint32_t uncompressed = 0, compressed = 0;
        std::memcpy(&n, bytes.data() + p, 8);
        std::memcpy(&uncompressed, bytes.data() + p + 12, 4);
        std::memcpy(&compressed, bytes.data() + p + 20, 4);
        if (n >= 16 && uncompressed == 2048 && int64_t(compressed) == n) return p;
    }
    return std::string::npos;
}

// OpenVDB reads an uncompressed chunk of its declared size into the buffer sized for the
// expected one before it compares the two, a heap overflow (a fuzz finding), and Blosc
// decompresses by its own header. A chunk size that is not the expected one, and a Blosc
// header that disagrees with the chunk, are refused before OpenVDB reads the file.
TEST(VdbGrid, DataChunksOfTheWrongSizeAreRefused) {
    const std::string path = tempPath("chunk.vdb");
    const std::string bytes = oneLeafFileBytes(path, "density");
    ASSERT_NO_THROW(loadVdbGrid(path));
    const size_t chunk = leafChunkAt(bytes);
    ASSERT_NE(chunk, std::string::npos);
    const auto refusedWith = [&](size_t at, const void* value, size_t n,
                                 const std::string& needle) {
        std::string b = bytes;
        std::memcpy(b.data() + at, value, n);
        std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
        expectVdbError(path, "density", needle);
    };
    const int64_t tooLong = -(2048 + 199), huge = std::numeric_limits<int64_t>::min();
    refusedWith(chunk, &tooLong, 8, "uncompressed chunk of 2247 bytes where 2048 are expected");
    refusedWith(chunk, &huge, 8, "where 2048 are expected");
    uint32_t compressed = 0;
    std::memcpy(&compressed, bytes.data() + chunk + 20, 4);
    const uint32_t longer = compressed + 1, larger = 4096;
    refusedWith(chunk + 20, &longer, 4, "Blosc block whose sizes disagree");
    refusedWith(chunk + 12, &larger, 4, "Blosc block whose sizes disagree");
    std::remove(path.c_str());
}

// OpenVDB reads an instanced grid's tree from its parent, which may sit under any name:
// a corrupt chunk in the parent's tree is refused when the instance is asked for.
TEST(VdbGrid, TheTreeOfAnInstancedGridsParentIsChecked) {
    const std::string path = tempPath("instance.vdb");
    std::string bytes = oneLeafFileBytes(path, "temperature", "density");
    const VdbGrid density = loadVdbGrid(path, "density");
    EXPECT_EQ(density.activeVoxels, 512u);
    const size_t chunk = leafChunkAt(bytes);
    ASSERT_NE(chunk, std::string::npos);
    ASSERT_EQ(leafChunkAt(bytes.substr(chunk + 1)), std::string::npos) << "one tree only";
    const int64_t tooLong = -4096;
    std::memcpy(bytes.data() + chunk, &tooLong, 8);
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    expectVdbError(path, "density", std::vector<std::string>{"'temperature'", "chunk"});
    std::remove(path.c_str());
}

// Active tiles become voxels. A tile one level above the leaves' parents (128^3 voxels)
// loads as its voxels; a root-level tile (4096^3 voxels, 17 bytes in the file; a fuzz
// finding that took 23 GB) is refused.
TEST(VdbGrid, ActiveTilesLoadAsVoxelsWithinABound) {
    openvdb::initialize();
    const std::string path = tempPath("tiles.vdb");
    const auto writeTile = [&](openvdb::Index level) {
        auto g = openvdb::FloatGrid::create(0.0f);
        g->setName("density");
        g->tree().addTile(level, openvdb::Coord(0), 0.5f, true);
        openvdb::io::File(path).write({g});
    };
    writeTile(2);  // a tile of the level-2 internal node: 128^3 voxels
    const VdbGrid g = loadVdbGrid(path);
    EXPECT_EQ(g.activeVoxels, size_t(128 * 128 * 128));
    writeTile(3);  // a root tile: 4096^3 voxels
    expectVdbError(path, "density",
                   std::vector<std::string>{"active tiles of more than 1073741824 voxels"});
    std::remove(path.c_str());
}

// Half-float grids (stored values of 2 bytes, tile and background values of 4) load, and
// a repeated name is picked as OpenVDB picks it: "density" is the first, "density[1]" the
// second. A grid with a frustum transform does not stop another grid of the file from
// loading; asked for itself, it is refused before OpenVDB reads its tree.
TEST(VdbGrid, HalfFloatsRepeatedNamesAndFrustumNeighboursLoad) {
    openvdb::initialize();
    const std::string path = tempPath("half.vdb");
    {
        openvdb::GridPtrVec grids;
        for (int k = 0; k < 2; ++k) {
            auto g = openvdb::FloatGrid::create(0.0f);
            g->setName("density");
            g->setSaveFloatAsHalf(true);
            for (int i = 0; i < 100; ++i)
                g->tree().setValue(openvdb::Coord(i, k, 0), 0.25f * float(k + 1));
            grids.push_back(g);
        }
        auto frustum = openvdb::FloatGrid::create(0.0f);
        frustum->setName("frustum");
        frustum->setTransform(openvdb::math::Transform::createFrustumTransform(
            openvdb::BBoxd(openvdb::Vec3d(0), openvdb::Vec3d(10)), 0.5, 1.0, 1.0));
        frustum->tree().setValue(openvdb::Coord(1, 1, 1), 1.0f);
        grids.push_back(frustum);
        openvdb::io::File(path).write(grids);
    }
    const VdbGrid first = loadVdbGrid(path, "density");
    const VdbGrid second = loadVdbGrid(path, "density[1]");
    EXPECT_EQ(first.activeVoxels, 100u);
    EXPECT_EQ(second.activeVoxels, 100u);
    EXPECT_NEAR(first.grid->maxValue(), 0.25f, 1e-3f);
    EXPECT_NEAR(second.grid->maxValue(), 0.5f, 1e-3f);
    expectVdbError(path, "frustum", "other than an affine map");
    std::remove(path.c_str());
}

TEST(VdbGrid, GridsOfOneFileArePickedByName) {
    openvdb::initialize();
    const std::string path = tempPath("two.vdb");
    openvdb::GridPtrVec grids;
    for (const auto& [name, value] : {std::pair{"density", 2.0f}, std::pair{"temperature", 7.0f}}) {
        auto grid = openvdb::FloatGrid::create(0.0f);
        grid->setName(name);
        auto acc = grid->getAccessor();
        for (int i = 0; i < 4; ++i) acc.setValue(openvdb::Coord(i, 0, 0), value);
        grids.push_back(grid);
    }
    openvdb::io::File(path).write(grids);
    const VdbGrid density = loadVdbGrid(path, "density");
    const VdbGrid temperature = loadVdbGrid(path, "temperature");
    EXPECT_EQ(density.grid->maxValue(), 2.0f);
    EXPECT_EQ(temperature.grid->maxValue(), 7.0f);
    expectVdbError(path, "albedo", {"'albedo'", "density", "temperature"});
    std::remove(path.c_str());
}

// Two voxels 4000 voxels apart on every axis: a dense box would hold 6 * 10^10 voxels.
TEST(VdbGrid, MemoryFollowsTheActiveVoxelsNotTheirBox) {
    openvdb::initialize();
    const std::string path = tempPath("far.vdb");
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    grid->getAccessor().setValue(openvdb::Coord(-7, 0, 3), 1.5f);
    grid->getAccessor().setValue(openvdb::Coord(3993, 4000, 4003), 2.5f);
    openvdb::io::File(path).write({grid});
    const VdbGrid g = loadVdbGrid(path);
    std::remove(path.c_str());
    EXPECT_EQ(g.activeVoxels, 2u);
    EXPECT_LT(g.grid->memoryBytes(), size_t(8) << 20);
    const GridField f = VolumeGrid::makeVdb(g.grid, g.unitToWorld, path)->place(Transform(), false);
    EXPECT_FLOAT_EQ(f.eval(Vec3(-0.07f, 0.0f, 0.03f)).r, 1.5f);
    EXPECT_FLOAT_EQ(f.eval(Vec3(39.93f, 40.0f, 40.03f)).r, 2.5f);
    EXPECT_FLOAT_EQ(f.eval(Vec3(20.0f, 20.0f, 20.0f)).r, 0.0f);
}

// A grid with no active voxel, or whose active voxels are all zero, describes no medium:
// it loads (an empty medium is valid) but is warned about; a grid with density is not.
TEST(VdbGrid, AnEmptyGridIsWarnedAbout) {
    openvdb::initialize();
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    const std::string path = tempPath("empty.vdb");
    for (const float value : {-1.0f, 0.0f, 0.5f}) {  // -1: no active voxel at all
        auto grid = openvdb::FloatGrid::create(0.0f);
        grid->setName("density");
        if (value >= 0) grid->getAccessor().setValue(openvdb::Coord(1, 2, 3), value);
        openvdb::io::File(path).write({grid});
        warnings.clear();
        const VdbGrid g = loadVdbGrid(path);
        const bool warned = std::any_of(warnings.begin(), warnings.end(), [&](const auto& w) {
            return w.find(path) != std::string::npos &&
                   w.find("zero everywhere") != std::string::npos;
        });
        EXPECT_EQ(warned, value <= 0.0f) << "value " << value;
    }
    setLogSink(nullptr);
    std::remove(path.c_str());
}

TEST(VdbGrid, BadInputGivesClearErrors) {
    expectVdbError("/nonexistent/dir/cloud.vdb", "density", "cannot read");
    const std::string named = tempPath("named.vdb");
    writeSphere(named, "smoke", 1.0f);
    expectVdbError(named, "density", "smoke");  // lists the grids it has
    std::remove(named.c_str());

    const std::string vec = tempPath("vec.vdb");
    {
        auto grid = openvdb::Vec3SGrid::create();
        grid->setName("density");
        grid->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 2, 3));
        openvdb::io::File(vec).write({grid});
    }
    expectVdbError(vec, "density", "float grid");
    std::remove(vec.c_str());

    const std::string negative = tempPath("negative.vdb");
    writeSphere(negative, "density", -1.0f);
    expectVdbError(negative, "density", "negative");
    std::remove(negative.c_str());

    const std::string garbage = tempPath("garbage.vdb");
    {
        std::FILE* f = std::fopen(garbage.c_str(), "wb");
        std::fputs("not a vdb file", f);
        std::fclose(f);
    }
    expectVdbError(garbage, "density", "not a valid OpenVDB file");
    std::remove(garbage.c_str());
}

}  // namespace
}  // namespace ears
