// Output files appear whole or not at all: write to a temporary name beside the target, then
// rename (atomic on POSIX within one file system).
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace avatar {

/// Calls write(tmpPath), then renames tmpPath to path. If write throws, the temporary file is
/// removed and the exception propagates; an existing file at path is left untouched.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string&)>& write);

/// A text file written through writeFileAtomically: `body` writes to a stream with `precision`
/// significant digits; a file that cannot be opened or a failed write throws naming the path.
void writeTextAtomically(const std::string& path, int precision,
                         const std::function<void(std::ostream&)>& body);

/// Throws std::runtime_error("<path>: <what>") — one format for every file error.
[[noreturn]] void throwFileError(const std::string& path, const std::string& what);

}  // namespace avatar
