// One "key=value" line per avatar property, the format `avatar info` and `avatar demo` print.
#pragma once

#include "avatar/vdb/avatar.h"

#include <iosfwd>
#include <string>

namespace avatar::cli {

void printAvatar(std::ostream& out, const std::string& name, const Avatar& avatar);

}  // namespace avatar::cli
