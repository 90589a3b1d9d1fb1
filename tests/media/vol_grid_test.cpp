// Mitsuba .vol grids: round trip, placement in both dialects (file box / unit cube,
// node- / cell-centred samples, the volume's to_world) and clear errors for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "media/vol_grid.h"
#include "media/volume_grid.h"

namespace ears {
namespace {

std::string tempPath(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return (std::filesystem::temp_directory_path() /
            ("ears_media_" + std::string(info->name()) + "_" + name))
        .string();
}

DenseGrid testGrid(int channels) {
    std::vector<float> data;
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x)
                for (int c = 0; c < channels; ++c) data.push_back(float(x + 10 * y + 100 * z + c));
    return DenseGrid(5, 4, 3, channels, std::move(data));
}

Bounds3 box(Vec3 lo, Vec3 hi) {
    Bounds3 b;
    b.lo = lo;
    b.hi = hi;
    return b;
}

TEST(VolGrid, RoundTrip) {
    for (int channels : {1, 3}) {
        const std::string path = tempPath("roundtrip.vol");
        const DenseGrid g = testGrid(channels);
        writeVolFile(path, g, box(Vec3(-1, 0, 2), Vec3(3, 1, 5)));
        const VolFile f = readVolFile(path);
        EXPECT_EQ(f.grid->nx(), 5);
        EXPECT_EQ(f.grid->ny(), 4);
        EXPECT_EQ(f.grid->nz(), 3);
        EXPECT_EQ(f.grid->channels(), channels);
        EXPECT_EQ(f.grid->data(), g.data());
        EXPECT_EQ(f.bounds.lo, Vec3(-1, 0, 2));
        EXPECT_EQ(f.bounds.hi, Vec3(3, 1, 5));
        std::remove(path.c_str());
    }
}

TEST(VolGrid, PlacementFollowsTheDialect) {
    const std::string path = tempPath("place.vol");
    writeVolFile(path, testGrid(1), box(Vec3(-1, 0, 2), Vec3(3, 1, 5)));
    const VolFile f = readVolFile(path);
    std::remove(path.c_str());
    const auto vol = VolumeGrid::makeVol(f.grid, f.bounds, path);

    // Mitsuba 0.5/0.6: node-centred samples spanning the file's box.
    const GridField legacy = vol->place(Transform(), false);
    EXPECT_FLOAT_EQ(legacy.eval(Vec3(-1, 0, 2)).r, 0.0f);
    EXPECT_FLOAT_EQ(legacy.eval(Vec3(3, 1, 5)).r, 4 + 30 + 200);
    EXPECT_FLOAT_EQ(legacy.eval(Vec3(0, 0, 2)).r, 1.0f);     // x index (0 + 1) / 4 * 4 = 1
    EXPECT_FLOAT_EQ(legacy.eval(Vec3(3.1f, 1, 5)).r, 0.0f);  // outside the box
    EXPECT_EQ(legacy.worldBounds().lo, Vec3(-1, 0, 2));

    // Mitsuba 3 default (use_grid_bbox = false): the unit cube, cell-centred samples.
    const GridField m3 = vol->place(Transform(), true);
    EXPECT_FLOAT_EQ(m3.eval(Vec3(0.5f / 5, 0.5f / 4, 0.5f / 3)).r, 0.0f);
    EXPECT_FLOAT_EQ(m3.eval(Vec3(1.5f / 5, 0.5f / 4, 0.5f / 3)).r, 1.0f);
    EXPECT_FLOAT_EQ(m3.eval(Vec3(0.01f, 0.01f, 0.01f)).r, 0.0f);  // clamped to the edge voxel
    EXPECT_FLOAT_EQ(m3.eval(Vec3(0.999f, 0.999f, 0.999f)).r, 234.0f);
    EXPECT_FLOAT_EQ(m3.eval(Vec3(1.01f, 0.5f, 0.5f)).r, 0.0f);

    // use_grid_bbox = true with the volume's to_world and a medium transform on top.
    auto withBox = std::make_shared<VolumeGrid>(*vol);
    withBox->useGridBbox = true;
    withBox->toWorld = Transform::scale(Vec3(2.0f));
    const GridField placed = withBox->place(Transform::translate(Vec3(10, 0, 0)), true);
    const Bounds3 b = placed.worldBounds();
    EXPECT_NEAR(b.lo.x, 8.0f, 1e-5f);
    EXPECT_NEAR(b.hi.x, 16.0f, 1e-5f);
    EXPECT_NEAR(b.hi.z, 10.0f, 1e-5f);
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::vector<unsigned char> validBytes() {
    const std::string path = tempPath("valid.vol");
    writeVolFile(path, testGrid(1), box(Vec3(0.0f), Vec3(1.0f)));
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    std::remove(path.c_str());
    return bytes;
}

void expectVolError(const std::vector<unsigned char>& bytes, const std::string& needle,
                    const std::string& name) {
    const std::string path = tempPath(name);
    writeBytes(path, bytes);
    try {
        readVolFile(path);
        ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
    std::remove(path.c_str());
}

void putInt(std::vector<unsigned char>& b, size_t at, int32_t v) { std::memcpy(&b[at], &v, 4); }
void putFloat(std::vector<unsigned char>& b, size_t at, float v) { std::memcpy(&b[at], &v, 4); }

TEST(VolGrid, BadFilesGiveClearErrors) {
    try {
        readVolFile("/nonexistent/dir/missing.vol");
        ADD_FAILURE() << "no error for a missing file";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/missing.vol"), std::string::npos);
    }
    const std::vector<unsigned char> good = validBytes();
    auto b = good;
    b[0] = 'X';
    expectVolError(b, "magic", "magic.vol");
    b = good;
    b[3] = 2;
    expectVolError(b, "version", "version.vol");
    b = good;
    putInt(b, 4, 2);
    expectVolError(b, "encoding", "encoding.vol");
    b = good;
    putInt(b, 20, 2);
    expectVolError(b, "channels", "channels.vol");
    b = good;
    putInt(b, 8, -5);
    expectVolError(b, "resolution", "resolution.vol");
    b = good;
    b.resize(b.size() - 4);
    expectVolError(b, "truncated", "truncated.vol");
    expectVolError(std::vector<unsigned char>(good.begin(), good.begin() + 20), "header",
                   "header.vol");
    b = good;
    putFloat(b, 48 + 4 * 7, -50.0f);  // the grid's maximum is 234
    expectVolError(b, "negative", "negative.vol");
    b = good;
    putFloat(b, 48 + 4 * 3, std::nanf(""));
    expectVolError(b, "non-finite", "nan.vol");
    b = good;
    putFloat(b, 36, -1.0f);  // max.x below min.x
    expectVolError(b, "bounding box", "bbox.vol");
}

TEST(VolGrid, TinyNegativeRingingIsClampedWithAWarning) {
    std::vector<std::string> warnings;
    setLogSink([&](const std::string& level, const std::string& message) {
        if (level == "warning") warnings.push_back(message);
    });
    std::vector<float> data(5 * 4 * 3, 1.5f);
    data[3] = -0.004f;  // like lajolla's colored_density.vol
    const std::string path = tempPath("ringing.vol");
    writeVolFile(path, DenseGrid(5, 4, 3, 1, data), box(Vec3(0.0f), Vec3(1.0f)));
    const VolFile f = readVolFile(path);
    setLogSink(nullptr);
    std::remove(path.c_str());
    EXPECT_EQ(f.grid->data()[3], 0.0f);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(path), std::string::npos);
}

}  // namespace
}  // namespace ears
