#include "core/log.h"

#include <cstdio>
#include <mutex>

#include "core/error.h"

namespace ears {

namespace {
std::mutex gLogMutex;
LogSink gSink;
bool gQuiet = false;

void emit(const char* level, const std::string& message) {
    std::lock_guard<std::mutex> lock(gLogMutex);
    if (gSink) {
        gSink(level, message);
        return;
    }
    std::fprintf(stderr, "%s: %s\n", level, message.c_str());
}
}  // namespace

void logWarning(const std::string& message) { emit("warning", message); }
void logInfo(const std::string& message) {
    if (!gQuiet) emit("info", message);
}
void setLogSink(LogSink sink) {
    std::lock_guard<std::mutex> lock(gLogMutex);
    gSink = std::move(sink);
}
void setLogQuiet(bool quiet) { gQuiet = quiet; }

std::string formatLocation(const std::string& file, int line, const std::string& message) {
    if (file.empty()) return message;
    if (line <= 0) return file + ": " + message;
    return file + ":" + std::to_string(line) + ": " + message;
}

}  // namespace ears
