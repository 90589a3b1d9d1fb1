// Ctrl-C during a long render writes what was rendered so far and exits with 130; bad
// input exits non-zero with a message naming the file. Runs the real `ears` binary.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"
#include "render/render_session.h"

namespace ears {
namespace {

namespace fs = std::filesystem;

int runShell(const std::string& command) {
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `ears` with stdout and stderr in `log`, returns its pid.
pid_t spawnRender(const std::vector<std::string>& args, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644) != 0 ||
        posix_spawn_file_actions_adddup2(&actions, 1, 2) != 0) {
        posix_spawn_file_actions_destroy(&actions);
        return -1;
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int err = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return err == 0 ? pid : -1;
}

std::string readText(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// SIGINT (Ctrl-C) and SIGTERM (what cluster schedulers and `timeout` send) alike, sent
// once, or twice in quick succession as `timeout` does (to the process, then to its
// process group): one request, which must still write the image.
struct Interrupt {
    int signal;
    int times;
};
class InterruptSignal : public ::testing::TestWithParam<Interrupt> {};

TEST_P(InterruptSignal, WritesThePartialImage) {
    const int signal = GetParam().signal;
    const fs::path out =
        fs::temp_directory_path() /
        ("ears_interrupt_test_" + std::to_string(signal) + "_" + std::to_string(GetParam().times));
    fs::remove_all(out);
    fs::create_directories(out);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    const fs::path log = out / "log.txt";
    // Twice: an image large enough that finishing the tiles and writing the files outlast
    // the gap between the signals (at 64 x 64 the process is gone before the second).
    const int size = GetParam().times == 2 ? 1024 : 64;
    const std::string res = std::to_string(size) + "x" + std::to_string(size);
    const pid_t pid = spawnRender(
        {EARS_BINARY, scene, "--time", "120", "--res", res, "-o", (out / "partial.exr").string()},
        log);
    ASSERT_GT(pid, 0);
    // SIGINT once the renderer says it is rendering (scene loading on a loaded machine can take
    // seconds, and an interrupt then rightly writes nothing), plus a second of samples.
    const auto start = std::chrono::steady_clock::now();
    const auto rendering = [&] { return readText(log).find("rendering ") != std::string::npos; };
    int status = 0;
    while (!rendering() && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        if (waitpid(pid, &status, WNOHANG) == pid)
            FAIL() << "ears exited before rendering: " << readText(log);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!rendering()) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        FAIL() << "no 'rendering' line within 60 s: " << readText(log);
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    kill(pid, signal);
    if (GetParam().times == 2) {
        // As `timeout` does, once the first has been handled (two signals sent back to back
        // merge into one pending signal) and well within the half second after which a
        // SIGINT counts as a second Ctrl-C.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        kill(pid, signal);
    }
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of writing the image";
    EXPECT_EQ(WEXITSTATUS(status), 130);
    ASSERT_TRUE(fs::exists(out / "partial.exr"));
    ASSERT_TRUE(fs::exists(out / "partial.png"));
    ASSERT_TRUE(fs::exists(out / "partial.json"));
    const Image img = readImage((out / "partial.exr").string());
    EXPECT_EQ(img.width(), size);
    double sum = 0;
    for (const Rgb& p : img.pixels()) sum += p.average();
    EXPECT_GT(sum, 0.0);
    std::ifstream json(out / "partial.json");
    std::stringstream text;
    text << json.rdbuf();
    EXPECT_NE(text.str().find("\"interrupted\": true"), std::string::npos);
    fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(CommandLine, InterruptSignal,
                         ::testing::Values(Interrupt{SIGINT, 1}, Interrupt{SIGTERM, 1},
                                           Interrupt{SIGINT, 2}, Interrupt{SIGTERM, 2}),
                         [](const ::testing::TestParamInfo<Interrupt>& param) {
                             return std::string(param.param.signal == SIGINT ? "Int" : "Term") +
                                    (param.param.times == 1 ? "Once" : "Twice");
                         });

// The output location is checked before rendering (an unwritable folder used to lose the
// finished image), folders and devices are refused with a message, and a render leaves no
// temporary files behind (issue 12).
TEST(CommandLine, OutputLocationsAreCheckedBeforeRendering) {
    const fs::path out = fs::temp_directory_path() / "ears_output_check_test";
    fs::remove_all(out);
    fs::create_directories(out);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/indirect-room.xml";
    const auto run = [&](const std::string& output, std::string* log) {
        const fs::path logPath = out / "log.txt";
        const std::string cmd = std::string(EARS_BINARY) + " " + scene + " --res 8x8 --spp 2 -o '" +
                                output + "' > '" + logPath.string() + "' 2>&1";
        const int status = std::system(cmd.c_str());
        *log = readText(logPath);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    std::string log;
    EXPECT_EQ(run((out / "folder").string() + "/", &log), 2);
    EXPECT_NE(log.find("is a folder"), std::string::npos) << log;
    EXPECT_EQ(run("/dev/null", &log), 2);
    EXPECT_NE(log.find("not a regular file"), std::string::npos) << log;
    std::ofstream(out / "plain.txt") << "a file, not a folder";
    EXPECT_EQ(run((out / "plain.txt" / "image.exr").string(), &log), 2);
    EXPECT_NE(log.find("cannot create the folder"), std::string::npos) << log;
    EXPECT_EQ(log.find("rendering"), std::string::npos) << "rendered before failing: " << log;
    EXPECT_EQ(run((out / "ok" / "image.exr").string(), &log), 0) << log;
    for (const auto& entry : fs::directory_iterator(out / "ok"))
        EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
    EXPECT_TRUE(fs::exists(out / "ok" / "image.json"));
    fs::remove_all(out);
}

// A write that fails part-way (a full disk; here the shell's file-size limit, with the
// signal it sends ignored, so that writes fail with EFBIG as they would with ENOSPC) is an
// error naming the file, not a silent exit 0, and it leaves the files of the earlier render
// of the same name as they were, with no temporary file behind (issue 12).
TEST(CommandLine, AFailedWriteIsAnErrorAndKeepsTheEarlierFiles) {
    const fs::path out = fs::temp_directory_path() / "ears_failed_write_test";
    fs::remove_all(out);
    fs::create_directories(out);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/indirect-room.xml";
    const fs::path image = out / "image.exr";
    const auto run = [&](const std::string& limit, std::string* log) {
        const fs::path logPath = out / "log.txt";
        const std::string cmd = "bash -c \"trap '' XFSZ; " + limit + std::string(EARS_BINARY) +
                                " " + scene + " --res 64x64 --spp 1 -o '" + image.string() +
                                "'\" > '" + logPath.string() + "' 2>&1";
        const int status = std::system(cmd.c_str());
        *log = readText(logPath);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    std::string log;
    ASSERT_EQ(run("", &log), 0) << log;
    const std::string exr = readText(image), png = readText(out / "image.png"),
                      json = readText(out / "image.json");
    ASSERT_GT(exr.size(), 8192u);                     // larger than the limit below
    EXPECT_NE(run("ulimit -f 8; ", &log), 0) << log;  // 8 blocks of 512 bytes
    // The message names the file asked for, not the temporary one it was written under.
    EXPECT_NE(log.find(image.string() + ": cannot write"), std::string::npos) << log;
    EXPECT_EQ(log.find(".partial"), std::string::npos) << log;
    EXPECT_EQ(readText(image), exr);
    EXPECT_EQ(readText(out / "image.png"), png);
    EXPECT_EQ(readText(out / "image.json"), json);
    for (const auto& entry : fs::directory_iterator(out))
        EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
    fs::remove_all(out);
}

// A time budget shorter than one pass still renders one whole pass (issue 12: it wrote a
// black 0-spp image with exit 0).
TEST(CommandLine, ATinyTimeBudgetRendersOnePass) {
    const fs::path out = fs::temp_directory_path() / "ears_tiny_budget_test";
    fs::remove_all(out);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/indirect-room.xml";
    const std::string cmd = std::string(EARS_BINARY) + " " + scene +
                            " --time 1e-9 --res 16x16 -q -o " + (out / "tiny.exr").string() +
                            " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string json = readText(out / "tiny.json");
    EXPECT_NE(json.find("\"min\": 1"), std::string::npos) << json;
    const Image img = readImage((out / "tiny.exr").string());
    double sum = 0;
    for (const Rgb& p : img.pixels()) sum += p.average();
    EXPECT_GT(sum, 0.0);
    fs::remove_all(out);
}

// A reference must not reuse the random sequence of the renders it judges: they would share
// its first samples and their measured error would shrink.
TEST(CommandLine, ReferenceRendersWithItsOwnRandomSequence) {
    const fs::path dir = fs::temp_directory_path() / "ears_reference_seed_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    const std::string ears = EARS_BINARY;
    ASSERT_EQ(runShell(ears + " reference " + scene + " --spp 2 --res 16x12 -q -o " +
                       (dir / "ref.exr").string() + " > /dev/null 2>&1"),
              0);
    // The scene's sampler seed is 0; the reference's is offset from it.
    const nlohmann::json refStats = nlohmann::json::parse(readText(dir / "ref.json"));
    EXPECT_EQ(refStats.at("seed").get<uint64_t>(), kReferenceSeedOffset);

    // Comparing against it with the default seed is quiet; with the reference's seed, warned.
    const fs::path quietLog = dir / "quiet.txt", warnLog = dir / "warn.txt";
    ASSERT_EQ(runShell(ears + " compare " + scene +
                       " --spp 1 --res 16x12 --methods classic --reference " +
                       (dir / "ref.exr").string() + " -o " + (dir / "cmp").string() + " > " +
                       quietLog.string() + " 2>&1"),
              0);
    EXPECT_EQ(readText(quietLog).find("share"), std::string::npos) << readText(quietLog);
    ASSERT_EQ(
        runShell(ears + " compare " + scene + " --spp 1 --res 16x12 --methods classic --seed " +
                 std::to_string(kReferenceSeedOffset) + " --reference " +
                 (dir / "ref.exr").string() + " -o " + (dir / "cmp").string() + " > " +
                 warnLog.string() + " 2>&1"),
        0);
    EXPECT_NE(readText(warnLog).find("share its first samples"), std::string::npos)
        << readText(warnLog);
    fs::remove_all(dir);
}

TEST(CommandLine, BadSceneExitsWithTwoAndNamesTheFile) {
    const fs::path dir = fs::temp_directory_path() / "ears_bad_scene_test";
    fs::create_directories(dir);
    {
        std::ofstream bad(dir / "bad.xml");
        bad << "<scene version=\"3.0.0\">\n  <bsdf type=\"nosuchbsdf\"/>\n</scene>\n";
    }
    const fs::path log = dir / "log.txt";
    const int code =
        runShell(std::string(EARS_BINARY) + " " + (dir / "bad.xml").string() + " -q -o " +
                 (dir / "x.exr").string() + " > " + log.string() + " 2>&1");
    EXPECT_EQ(code, 2);
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("bad.xml:2"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("nosuchbsdf"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("diffuse"), std::string::npos)
        << "the known types are listed: " << text.str();
    EXPECT_FALSE(fs::exists(dir / "x.exr"));
    fs::remove_all(dir);
}

// Option values out of range, NaN, negative seeds, devices as scene files and huge films
// are input errors (exit 2) with a message in words, before anything is rendered; a -D
// that the scene never mentions is warned about (issue 12, item 10).
TEST(CommandLine, BadOptionValuesAreInputErrorsInWords) {
    const fs::path dir = fs::temp_directory_path() / "ears_bad_options_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = std::string(EARS_SOURCE_DIR) + "/scenes/cornell-spheres.xml";
    const fs::path log = dir / "log.txt";
    const auto run = [&](const std::string& args) {
        return runShell(std::string(EARS_BINARY) + " " + args + " -o " + (dir / "x.exr").string() +
                        " > " + log.string() + " 2>&1");
    };
    struct Case {
        std::string args, expected;
    };
    const std::vector<Case> cases = {
        {scene + " --time nan", "number of seconds from 1e-9 to 1e9"},
        {scene + " --time 2e9", "number of seconds from 1e-9 to 1e9"},
        {scene + " --rrs ''", "expected a method name, got an empty value"},
        {scene + " --rrs-medium ''", "expected a method name, got an empty value"},
        {scene + " --integrator ''", "expected an integrator name, got an empty value"},
        {scene + " --memory-cap nan", "MiB"},
        {scene + " --rrs ears-rrs --memory-cap 0.01", "below the statistics cache's minimum of"},
        {scene + " --splitting-max nan", "factor from 1 to 1e6"},
        {scene + " --splitting-min inf", "factor from 1e-6 to 1"},
        {scene + " --seed -1", "whole number from 0 to 2^64 - 1"},
        {scene + " --seed 18446744073709551616", "whole number from 0 to 2^64 - 1"},
        {scene + " --max-depth 99999999", "-1 (unlimited) or a depth from 1 to 65536"},
        {scene + " --max-depth 0", "-1 (unlimited)"},
        {scene + " --spp 0", "whole number of samples from 1 to 2^30"},
        {scene + " --spp 2.5", "whole number of samples"},
        {scene + " --relative-error mse", "relmse"},
        {scene + " --split-rounding exact", "model"},
        {scene + " --image-factor-scale 0", "factor from 0.001 to 1000"},
        {scene + " --medium-bin-pooling sometimes", "adaptive"},
        {scene + " --cache-early-use -1", "whole number of samples from 0 to 2^40"},
        {scene + " --cache-usable-samples 0", "whole number of samples from 1 to 2^40"},
        {scene + " --res 100000x100000", "2^28"},
        {scene + " --checkpoints ,", "--checkpoints expects increasing positive seconds"},
        {scene + " --checkpoints 5,,10", "--checkpoints expects increasing positive seconds"},
        {scene + " --checkpoints 5,10,", "--checkpoints expects increasing positive seconds"},
        {scene + " --checkpoints ''", "expected times in seconds such as 5,10,20"},
        {"generate-cloud " + (dir / "c.vdb").string() + " --seed -1",
         "whole number from 0 to 2^64 - 1"},
        {"/dev/zero", "not a regular file"},
        {dir.string(), "directory"},
    };
    for (const Case& c : cases) {
        EXPECT_EQ(run(c.args), 2) << c.args << ": " << readText(log);
        const std::string text = readText(log);
        EXPECT_NE(text.find(c.expected), std::string::npos) << c.args << ": " << text;
        EXPECT_LT(text.size(), 400u) << "a message, not a dump: " << text;
        EXPECT_FALSE(fs::exists(dir / "x.exr")) << c.args;
    }
    // A cap below the cache's initial grid: fewer pre-split levels, said before the render,
    // and the cap holds.
    EXPECT_EQ(run(scene + " --res 8x8 --spp 4 --threads 2 --rrs ears-rrs --memory-cap 1"), 0)
        << readText(log);
    EXPECT_NE(readText(log).find("levels of the statistics cache's initial grid"),
              std::string::npos)
        << readText(log);
    const nlohmann::json capped = nlohmann::json::parse(readText(dir / "x.json"));
    EXPECT_LT(capped["cache"]["presplit_depth"].get<int>(), 3) << capped["cache"].dump();
    EXPECT_LE(capped["cache"]["memory_bytes"].get<double>(),
              capped["cache"]["memory_cap_bytes"].get<double>())
        << capped["cache"].dump();
    // The learning methods' relative error is recorded, the relative MSE's form by default.
    EXPECT_EQ(capped["relative_error"], "relmse") << capped.dump();
    EXPECT_EQ(run(scene + " --res 8x8 --spp 4 --rrs adrrs --relative-error offset"), 0)
        << readText(log);
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "x.json"))["relative_error"], "offset");
    // EARS-RRS records how its splitting factor treats rounding, the paper's way by default.
    EXPECT_EQ(capped["split_rounding"], "ignore") << capped.dump();
    EXPECT_EQ(run(scene + " --res 8x8 --spp 4 --rrs ears-rrs --split-rounding model"), 0)
        << readText(log);
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "x.json"))["split_rounding"], "model");
    // The EARS methods record the image factor's scale, 1 unless given.
    EXPECT_EQ(capped["image_factor_scale"], 1.0) << capped.dump();
    EXPECT_EQ(run(scene + " --res 8x8 --spp 4 --rrs ears-rr --image-factor-scale 0.5"), 0)
        << readText(log);
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "x.json"))["image_factor_scale"], 0.5);
    // The cache records its usable count and the early use of surface bins (on by default).
    EXPECT_EQ(capped["cache"]["usable_samples"], 40000) << capped.dump();
    EXPECT_EQ(capped["cache"]["early_use_min_samples"], 256) << capped.dump();
    EXPECT_EQ(run(scene + " --res 8x8 --spp 4 --rrs adrrs --cache-early-use 0 " +
                  "--cache-usable-samples 5000"),
              0)
        << readText(log);
    const nlohmann::json byCount = nlohmann::json::parse(readText(dir / "x.json"));
    EXPECT_EQ(byCount["cache"]["early_use_min_samples"], 0) << byCount.dump();
    EXPECT_EQ(byCount["cache"]["usable_samples"], 5000) << byCount.dump();
    // The cache records whether its medium nodes choose their pooling: adaptively by
    // default where there are media, never without (no medium node to pool).
    EXPECT_EQ(capped["cache"]["medium_bin_pooling"], "off") << capped.dump();
    EXPECT_EQ(capped["cache"]["pooled_medium_bin_fraction"], 0.0) << capped.dump();
    const std::string foggy = std::string(EARS_SOURCE_DIR) + "/scenes/fog-caustic.xml";
    EXPECT_EQ(run(foggy + " --res 8x8 --spp 4 --rrs adrrs"), 0) << readText(log);
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "x.json"))["cache"]["medium_bin_pooling"],
              "adaptive");
    EXPECT_EQ(run(foggy + " --res 8x8 --spp 4 --rrs adrrs --medium-bin-pooling off"), 0)
        << readText(log);
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "x.json"))["cache"]["medium_bin_pooling"],
              "off");
    // A reference with a NaN pixel is refused rather than judged against (relMSE read 1e30).
    Image nanReference(8, 8);
    nanReference.at(3, 4) = Rgb(std::nanf(""), 0.5f, 0.5f);
    writeExr((dir / "nan_ref.exr").string(), nanReference);
    EXPECT_EQ(run("compare " + scene + " --res 8x8 --spp 1 --methods classic --reference " +
                  (dir / "nan_ref.exr").string()),
              2)
        << readText(log);
    EXPECT_NE(readText(log).find("1 pixels with NaN"), std::string::npos) << readText(log);
    // compare renders its --methods: a --rrs, an empty method or two methods that would
    // render the same are errors before any render.
    writeExr((dir / "ref.exr").string(), Image(8, 8));
    const std::string compare =
        "compare " + scene + " --res 8x8 --spp 1 --reference " + (dir / "ref.exr").string() + " ";
    // run() appends "-o <dir>/x.exr", compare's stem (its rows would be x.exr_<method>.*):
    // nothing new may appear in the folder.
    const auto filesInDir = [&] {
        return std::distance(fs::directory_iterator(dir), fs::directory_iterator());
    };
    const auto before = filesInDir();
    for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
             {"--methods classic --rrs bogus", "--rrs 'bogus' is not used"},
             {"--methods classic,", "separated by single commas"},
             {"--methods classic,,adrrs", "separated by single commas"},
             {"--methods classic,classicRR", "would both render classic"},
             {"--methods classic,adrrs --rrs-surface none --rrs-medium none",
              "would both render none"}}) {
        EXPECT_EQ(run(compare + args), 2) << args << ": " << readText(log);
        EXPECT_NE(readText(log).find(expected), std::string::npos) << args << ": " << readText(log);
        EXPECT_EQ(filesInDir(), before) << args << ": wrote something";
    }
    // A scene's own unknown method is an error at its line.
    {
        std::ofstream bad(dir / "bad_method.xml");
        bad << "<scene version=\"3.0.0\">\n"
               "  <integrator type=\"recursive_path\">\n"
               "    <string name=\"rrsStrategy\" value=\"bogus\"/>\n"
               "  </integrator>\n"
               "  <shape type=\"sphere\"><bsdf type=\"diffuse\"/></shape>\n"
               "</scene>\n";
    }
    EXPECT_EQ(run((dir / "bad_method.xml").string() + " --res 8x8 --spp 1"), 2) << readText(log);
    EXPECT_NE(readText(log).find("bad_method.xml:2: rrsStrategy: unknown RRS method 'bogus'"),
              std::string::npos)
        << readText(log);
    EXPECT_EQ(run(scene + " --res 8x8 --spp 1 -D sppp=4"), 0) << readText(log);
    EXPECT_NE(readText(log).find("-D sppp=4"), std::string::npos) << readText(log);
    EXPECT_NE(readText(log).find("ignored"), std::string::npos) << readText(log);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace ears
