// Error types. Scene errors carry the file and line so the CLI can point at the input.
#pragma once

#include <stdexcept>
#include <string>

namespace ears {

// A problem in user input (scene file, referenced resource, command-line value).
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Formats "file:line: message" (line 0 means "no line known").
std::string formatLocation(const std::string& file, int line, const std::string& message);

}  // namespace ears
