// OutputFileSet: files are written under temporary names and renamed together; a failure
// names the file the user asked for and leaves nothing behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/output_files.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

TEST(OutputFileSet, WrittenFilesAppearOnlyAtCommit) {
    const fs::path dir = freshFolder("ears_output_files_commit");
    const std::string a = (dir / "a.txt").string(), b = (dir / "b.txt").string();
    {
        OutputFileSet files;
        files.write(a, "first");
        files.writeWith(b, [](const std::string& temporary) {
            std::ofstream(temporary, std::ios::binary) << "second";
        });
        EXPECT_FALSE(fs::exists(a));
        EXPECT_FALSE(fs::exists(b));
        files.commit();
    }
    EXPECT_EQ(readText(a), "first");
    EXPECT_EQ(readText(b), "second");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
    fs::remove_all(dir);
}

// A writer's error about its temporary file is reported for the final name, every time the
// temporary name occurs; the uncommitted set removes what was written.
TEST(OutputFileSet, AWritersErrorNamesTheFinalFile) {
    const fs::path dir = freshFolder("ears_output_files_error");
    const std::string path = (dir / "image.exr").string();
    std::string message;
    {
        OutputFileSet files;
        files.write((dir / "image.json").string(), "{}");
        try {
            files.writeWith(path, [](const std::string& temporary) {
                std::ofstream(temporary, std::ios::binary) << "half";
                throw std::runtime_error(temporary + ": cannot write EXR (" + temporary +
                                         ": file too large)");
            });
        } catch (const std::runtime_error& e) {
            message = e.what();
        }
    }
    EXPECT_EQ(message, path + ": cannot write EXR (" + path + ": file too large)");
    EXPECT_TRUE(fs::is_empty(dir)) << "the temporary files are removed";
    fs::remove_all(dir);
}

}  // namespace
}  // namespace ears
