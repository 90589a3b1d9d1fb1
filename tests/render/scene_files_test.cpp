// Every scene the project ships, and every lajolla volumetric test scene, loads and renders
// a few samples to a finite, non-black image.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "media/procedural_cloud.h"
#include "media/vdb_grid.h"
#include "render/render_session.h"
#include "scene/loader.h"
#include "scene/scene.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

void renderBriefly(const fs::path& file, const std::map<std::string, std::string>& defines = {}) {
    LoadOptions load;
    load.defines = defines;
    load.filmWidth = load.filmHeight = 24;
    auto scene = loadScene(file.string(), load);
    SessionOptions options;
    options.spp = 4;
    options.seed = 3;
    const SessionResult r = runRenderSession(*scene, options, nullptr);
    double sum = 0;
    for (const Rgb& p : r.images.color.pixels()) {
        ASSERT_TRUE(p.isFinite()) << file;
        ASSERT_GE(p.minValue(), 0.0f) << file;
        sum += p.average();
    }
    EXPECT_GT(sum, 0.0) << file << " rendered black";
    EXPECT_EQ(r.run.counters.nonFiniteSamples, 0u) << file;
}

TEST(SceneFiles, ProjectScenesRender) {
    const fs::path dir = fs::path(EARS_SOURCE_DIR) / "scenes";
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".xml" || entry.path().stem() == "cloud") continue;
        SCOPED_TRACE(entry.path().string());
        renderBriefly(entry.path());
        ++count;
    }
    EXPECT_GE(count, 3);
}

TEST(SceneFiles, CloudSceneRendersWithItsGeneratedVdb) {
    // The cloud's density is generated, not shipped: write it next to a copy of the scene.
    const fs::path tmp = fs::temp_directory_path() / "ears_cloud_scene_test";
    fs::create_directories(tmp);
    fs::copy_file(fs::path(EARS_SOURCE_DIR) / "scenes/cloud.xml", tmp / "cloud.xml",
                  fs::copy_options::overwrite_existing);
    CloudParams params;
    params.resolution = 32;
    const DenseGrid grid = makeCloudDensity(params);
    const float voxel = 4.0f / float(grid.nx());
    writeVdbGrid((tmp / "cloud.vdb").string(), grid, voxel,
                 Vec3(-2 + voxel / 2, voxel / 2, -1.4f + voxel / 2));
    renderBriefly(tmp / "cloud.xml");
    LoadOptions load;
    auto scene = loadScene((tmp / "cloud.xml").string(), load);
    EXPECT_TRUE(scene->hasMedia());
    fs::remove_all(tmp);
}

TEST(SceneFiles, LajollaVolumetricScenesRender) {
    const fs::path dir = fs::path(EARS_SHARED_DIR) / "scenes/lajolla/volpath_test";
    if (!fs::exists(dir)) GTEST_SKIP() << "shared lajolla scenes not found at " << dir;
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".xml") continue;
        SCOPED_TRACE(entry.path().string());
        renderBriefly(entry.path());
        ++count;
    }
    EXPECT_EQ(count, 12);
}

TEST(SceneFiles, EarsCornellBoxRenders) {
    const fs::path file = fs::path(EARS_SHARED_DIR) / "scenes/ears-cbox/cbox.xml";
    if (!fs::exists(file)) GTEST_SKIP() << "shared EARS Cornell box not found at " << file;
    renderBriefly(file);
}

}  // namespace
}  // namespace ears
