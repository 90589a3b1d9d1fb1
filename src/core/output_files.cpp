#include "core/output_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "core/error.h"

namespace ears {

namespace fs = std::filesystem;

void checkOutputLocation(const std::string& path) {
    std::error_code ec;
    const fs::path p(path);
    if (path.empty() || path.back() == '/' || fs::is_directory(p, ec))
        throw InputError("output '" + path +
                         "' is a folder; give a file name such as out/image.exr");
    if (fs::exists(p, ec) && !fs::is_regular_file(p, ec))
        throw InputError("output '" + path + "' exists and is not a regular file");
    const fs::path dir = p.parent_path();
    if (!dir.empty()) {
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir))
            throw InputError("output '" + path + "': cannot create the folder '" + dir.string() +
                             "'" + (ec ? ": " + ec.message() : ""));
    }
    // A probe file: the only reliable test of permissions, read-only mounts and the like.
    const std::string probe = path + ".probe-" + std::to_string(::getpid());
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f)
        throw InputError("output '" + path +
                         "': cannot create files there: " + std::strerror(errno));
    std::fclose(f);
    std::remove(probe.c_str());
}

OutputFileSet::~OutputFileSet() {
    if (committed_) return;
    for (const auto& [temporary, final] : files_) std::remove(temporary.c_str());
}

std::string OutputFileSet::temporaryFor(const std::string& path) {
    const std::string temporary = path + ".partial-" + std::to_string(::getpid());
    files_.emplace_back(temporary, path);
    return temporary;
}

void OutputFileSet::write(const std::string& path, const std::string& bytes) {
    const std::string temporary = temporaryFor(path);
    std::ofstream out(temporary, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();  // a full disk shows here, when the data is flushed
    if (!out) throw std::runtime_error(path + ": cannot write the file (disk full?)");
}

void OutputFileSet::writeWith(const std::string& path,
                              const std::function<void(const std::string&)>& writer) {
    const std::string temporary = temporaryFor(path);
    try {
        writer(temporary);
    } catch (const std::runtime_error& e) {
        std::string message = e.what();
        if (message.find(temporary) == std::string::npos) throw;
        for (size_t at = message.find(temporary); at != std::string::npos;
             at = message.find(temporary, at + path.size()))
            message.replace(at, temporary.size(), path);
        if (dynamic_cast<const InputError*>(&e)) throw InputError(message);
        throw std::runtime_error(message);
    }
}

void OutputFileSet::commit() {
    for (const auto& [temporary, final] : files_) {
        std::error_code ec;
        fs::rename(temporary, final, ec);
        if (ec) throw std::runtime_error(final + ": cannot write the file: " + ec.message());
    }
    committed_ = true;
}

}  // namespace ears
