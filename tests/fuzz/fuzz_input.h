// What every fuzz target shares: the readers under test take file paths, so an input is
// written to a per-process scratch file first (in /dev/shm when it exists: no disk I/O per
// execution), and the documented failure of a reader, InputError (a clear message naming
// the file), is an accepted outcome. Anything else that escapes, a crash, a sanitizer
// report, a hang, is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/log.h"

namespace ears::fuzz {

// A scratch path with the given extension (readers dispatch on it), one per process so
// that parallel fuzzing jobs do not share files.
inline std::string scratchPath(const std::string& extension) {
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm")
                                          ? "/dev/shm"
                                          : std::filesystem::temp_directory_path();
    std::string name = "ears-fuzz-";
    name += std::to_string(getpid());
    name += extension;
    return (dir / name).string();
}

inline std::string writeScratch(const uint8_t* data, size_t size, const std::string& extension) {
    const std::string path = scratchPath(extension);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

// Runs `read` and accepts InputError; the fuzzers' inputs are hostile files, so the
// readers' warnings are silenced.
template <class F>
void acceptInputErrors(F&& read) {
    setLogQuiet(true);
    try {
        read();
    } catch (const InputError&) {
    }
}

}  // namespace ears::fuzz
