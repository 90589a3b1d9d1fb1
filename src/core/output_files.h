// Writing result files so that a failure is never silent and never leaves a mix of old and
// new files: every file is written under a temporary name, checked (a full disk shows only
// when the data is flushed), and the whole set is renamed into place together once all of
// it was written. The output location is checked before a render starts, so that an
// unwritable folder does not throw away a finished image.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace ears {

// Creates the folder of `path` if needed and checks that a file can be created there;
// throws InputError naming the path and the reason otherwise. `path` naming a directory or
// an existing non-regular file (a device such as /dev/null, a pipe) is an error too.
void checkOutputLocation(const std::string& path);

// A set of files written together. temporaryFor() gives the name to write each file under;
// commit() renames them all into place; files of a set that was not committed are removed.
class OutputFileSet {
public:
    OutputFileSet() = default;
    OutputFileSet(const OutputFileSet&) = delete;
    OutputFileSet& operator=(const OutputFileSet&) = delete;
    ~OutputFileSet();

    // The temporary name under which `path` is to be written.
    std::string temporaryFor(const std::string& path);
    // Writes `bytes` to the temporary file of `path`, checked; throws std::runtime_error
    // naming `path` when it cannot be written completely.
    void write(const std::string& path, const std::string& bytes);
    // Calls `writer` with the temporary name of `path`. A std::runtime_error (or InputError)
    // it throws whose message names the temporary file is rethrown, of the same of those
    // two types, with `path` in its place: the user asked for `path`, and the temporary file
    // is removed when the set is destroyed uncommitted. Other exceptions pass unchanged.
    void writeWith(const std::string& path, const std::function<void(const std::string&)>& writer);
    // Renames every file into place; throws std::runtime_error on failure.
    void commit();

private:
    std::vector<std::pair<std::string, std::string>> files_;  // (temporary, final)
    bool committed_ = false;
};

}  // namespace ears
