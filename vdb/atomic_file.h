// Output files appear whole or not at all: write to a temporary name beside the target, then
// rename (atomic on POSIX within one file system).
#pragma once

#include <functional>
#include <string>

namespace avatar {

/// Calls write(tmpPath), then renames tmpPath to path. If write throws, the temporary file is
/// removed and the exception propagates; an existing file at path is left untouched.
void writeFileAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Throws std::runtime_error("<path>: <what>") — one format for every file error.
[[noreturn]] void throwFileError(const std::string& path, const std::string& what);

}  // namespace avatar
