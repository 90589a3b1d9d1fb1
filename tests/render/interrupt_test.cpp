// Ctrl-C during a long render writes what was rendered so far and exits with 130; bad
// input exits non-zero with a message naming the file. Runs the real `ears` binary.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/image.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

int runShell(const std::string& command) {
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CommandLine, InterruptWritesThePartialImage) {
    const fs::path out = fs::temp_directory_path() / "ears_interrupt_test";
    fs::remove_all(out);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    // SIGINT after 3 s of a 120 s render.
    const int code = runShell("timeout --preserve-status -s INT 3 " + std::string(EARS_BINARY) + " " + scene +
                              " --time 120 --res 64x64 -q -o " + (out / "partial.exr").string() +
                              " > /dev/null 2>&1");
    EXPECT_EQ(code, 130);
    ASSERT_TRUE(fs::exists(out / "partial.exr"));
    ASSERT_TRUE(fs::exists(out / "partial.png"));
    ASSERT_TRUE(fs::exists(out / "partial.json"));
    const Image img = readImage((out / "partial.exr").string());
    EXPECT_EQ(img.width(), 64);
    double sum = 0;
    for (const Rgb& p : img.pixels()) sum += p.average();
    EXPECT_GT(sum, 0.0);
    std::ifstream json(out / "partial.json");
    std::stringstream text;
    text << json.rdbuf();
    EXPECT_NE(text.str().find("\"interrupted\": true"), std::string::npos);
    fs::remove_all(out);
}

TEST(CommandLine, BadSceneExitsWithTwoAndNamesTheFile) {
    const fs::path dir = fs::temp_directory_path() / "ears_bad_scene_test";
    fs::create_directories(dir);
    {
        std::ofstream bad(dir / "bad.xml");
        bad << "<scene version=\"3.0.0\">\n  <bsdf type=\"nosuchbsdf\"/>\n</scene>\n";
    }
    const fs::path log = dir / "log.txt";
    const int code = runShell(std::string(EARS_BINARY) + " " + (dir / "bad.xml").string() + " -q -o " +
                              (dir / "x.exr").string() + " > " + log.string() + " 2>&1");
    EXPECT_EQ(code, 2);
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("bad.xml:2"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("nosuchbsdf"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("diffuse"), std::string::npos) << "the known types are listed: " << text.str();
    EXPECT_FALSE(fs::exists(dir / "x.exr"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace ears
