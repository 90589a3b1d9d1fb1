// Shared helpers for the scene-loader tests: a private temporary folder for small scene
// files, and a log sink that collects warnings.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "scene/loader.h"

namespace ears::test {

class LoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               (std::string("ears_loader_") + info->test_suite_name() + "_" + info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
        setLogSink([this](const std::string& level, const std::string& message) {
            if (level == "warning") warnings_.push_back(message);
            if (level == "info") infos_.push_back(message);
        });
    }
    void TearDown() override {
        setLogSink(nullptr);
        std::filesystem::remove_all(dir_);
    }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    std::string write(const std::string& name, const std::string& contents) const {
        const std::filesystem::path p = dir_ / name;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream out(p, std::ios::binary);
        out << contents;
        return p.string();
    }

    // Writes `xml` as scene.xml and loads it.
    std::unique_ptr<Scene> load(const std::string& xml, const LoadOptions& options = {}) {
        return loadScene(write("scene.xml", xml), options);
    }

    // The message of the InputError that loading `xml` throws ("" if none is thrown).
    std::string loadError(const std::string& xml, const LoadOptions& options = {}) {
        try {
            load(xml, options);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }

    bool warned(const std::string& part) const {
        for (const std::string& w : warnings_)
            if (w.find(part) != std::string::npos) return true;
        return false;
    }
    bool infoed(const std::string& part) const {
        for (const std::string& m : infos_)
            if (m.find(part) != std::string::npos) return true;
        return false;
    }
    std::string allWarnings() const {
        std::string s;
        for (const std::string& w : warnings_) s += w + "\n";
        return s;
    }

    std::filesystem::path dir_;
    std::vector<std::string> warnings_;
    std::vector<std::string> infos_;
};

// A one-triangle OBJ file and a camera, so that scenes are complete.
inline const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

}  // namespace ears::test
