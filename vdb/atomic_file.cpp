#include "avatar/vdb/atomic_file.h"

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace avatar {

void throwFileError(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string&)>& write) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throwFileError(
        path, "cannot move the finished file into place (check the folder exists and is writable)");
  }
}

void writeTextAtomically(const std::string& path, int precision,
                         const std::function<void(std::ostream&)>& body) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    if (!out) throwFileError(tmp, "cannot open for writing");
    out << std::setprecision(precision);
    body(out);
    out.close();
    if (!out) throwFileError(tmp, "write failed (disk full?)");
  });
}

}  // namespace avatar
