// Resident memory of this process, from /proc/self/statm (Linux): what benchmarks report as
// memory per grain or per avatar.
#pragma once

#include <unistd.h>
#include <cstddef>
#include <fstream>

namespace avatar {

inline std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * std::size_t(::sysconf(_SC_PAGESIZE));
}

}  // namespace avatar
