// Warnings and notes go to stderr and can be captured by tests.
#pragma once

#include <functional>
#include <string>

namespace ears {

void logWarning(const std::string& message);
void logInfo(const std::string& message);

// Tests install a sink to inspect warnings; nullptr restores printing to stderr.
using LogSink = std::function<void(const std::string& level, const std::string& message)>;
void setLogSink(LogSink sink);
// Suppress info messages (the CLI's --quiet).
void setLogQuiet(bool quiet);

}  // namespace ears
