// The third-party validation scenes in ../shared/scenes must load (warnings allowed).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "scene/loader.h"
#include "scene/scene.h"

namespace ears {

namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(EARS_SHARED_DIR) / "scenes";

std::vector<fs::path> xmlFilesIn(const fs::path& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.path().extension() == ".xml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// Loads every file, quietly; returns the failures.
std::string loadAll(const std::vector<fs::path>& files, const LoadOptions& options = {}) {
    setLogSink([](const std::string&, const std::string&) {});
    std::string failures;
    for (const fs::path& f : files) {
        try {
            const auto scene = loadScene(f.string(), options);
            if (scene->shapes.empty()) failures += f.string() + ": no shapes\n";
        } catch (const std::exception& e) {
            failures += f.string() + ": " + e.what() + "\n";
        }
    }
    setLogSink(nullptr);
    return failures;
}

}  // namespace

TEST(LoaderSharedScenes, EarsCornellBox) {
    const fs::path file = kScenes / "ears-cbox" / "cbox.xml";
    if (!fs::exists(file)) GTEST_SKIP() << "shared scenes not found at " << kScenes;
    setLogSink([](const std::string&, const std::string&) {});
    const auto scene = loadScene(file.string());
    setLogSink(nullptr);
    EXPECT_EQ(scene->integrator.type, "recursive_path");
    EXPECT_EQ(scene->integrator.maxDepth, 40);
    EXPECT_EQ(scene->integrator.rrDepth, 1);
    EXPECT_EQ(scene->integrator.rrsStrategy, "EARS");
    EXPECT_FLOAT_EQ(scene->integrator.budgetSeconds, 60.0f);
    EXPECT_EQ(scene->film.width, 1024);
    EXPECT_EQ(scene->sampler.sampleCount, 1024);
    EXPECT_EQ(scene->shapes.size(), 8u);
    EXPECT_EQ(scene->emitters.size(), 1u);
    // The red wall's spectrum is red, the white one nearly grey.
    LoadOptions options;
    options.defines["rrsStrategy"] = "classicRR";
    setLogSink([](const std::string&, const std::string&) {});
    const auto classic = loadScene(file.string(), options);
    setLogSink(nullptr);
    EXPECT_EQ(classic->integrator.rrsStrategy, "classicRR");
}

TEST(LoaderSharedScenes, LajollaVolpathTestsAndVeach) {
    const fs::path dir = kScenes / "lajolla" / "volpath_test";
    if (!fs::exists(dir)) GTEST_SKIP() << "shared scenes not found at " << kScenes;
    std::vector<fs::path> files = xmlFilesIn(dir);
    EXPECT_GE(files.size(), 10u);
    files.push_back(kScenes / "lajolla" / "veach_mi" / "mi.xml");
    const std::string failures = loadAll(files);
    EXPECT_TRUE(failures.empty()) << failures;
}

TEST(LoaderSharedScenes, Mitsuba3ParticipatingMedia) {
    const fs::path dir = kScenes / "mitsuba3" / "tests" / "scenes" / "participating_media";
    if (!fs::exists(dir)) GTEST_SKIP() << "shared scenes not found at " << kScenes;
    const std::vector<fs::path> files = xmlFilesIn(dir);
    EXPECT_EQ(files.size(), 6u);
    EXPECT_TRUE(loadAll(files).empty()) << loadAll(files);
    LoadOptions options;
    options.defines["spp"] = "16";
    options.defines["integrator"] = "volpathmis";
    setLogSink([](const std::string&, const std::string&) {});
    const auto scene = loadScene(files.front().string(), options);
    setLogSink(nullptr);
    EXPECT_EQ(scene->sampler.sampleCount, 16);
    EXPECT_EQ(scene->integrator.type, "volpathmis");
    EXPECT_EQ(scene->integrator.maxDepth, 6);
    EXPECT_EQ(scene->film.width, 48);
    EXPECT_FALSE(scene->media.empty());
}

}  // namespace ears
