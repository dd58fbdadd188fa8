#include "avatar/vdb/vdb_file.h"

#include "avatar/vdb/atomic_file.h"
#include "avatar/vdb/float_grid.h"

#include <openvdb/io/File.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace avatar {

namespace {

constexpr const char* kSizeKey = "file_bytes";

/// Fixed width, so that stamping the real length does not change the length.
std::string sizeStamp(std::uintmax_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%020ju", bytes);
  return text;
}

void writeOnce(const std::string& path, const openvdb::GridPtrVec& grids, std::uintmax_t bytes) {
  openvdb::MetaMap meta;
  meta.insertMeta(kSizeKey, openvdb::StringMetadata(sizeStamp(bytes)));
  openvdb::io::File file(path);
  file.setCompression(openvdb::io::COMPRESS_BLOSC);
  file.write(grids, meta);
  file.close();
}

}  // namespace

void writeVdbFile(const std::string& path, const openvdb::GridPtrVec& grids) {
  ensureOpenVdbInitialized();
  writeFileAtomically(path, [&](const std::string& tmp) {
    try {
      writeOnce(tmp, grids, 0);
      writeOnce(tmp, grids, std::filesystem::file_size(tmp));
    } catch (const openvdb::Exception& e) {
      throwFileError(path, std::string("cannot write: ") + e.what());
    }
  });
}

openvdb::GridPtrVecPtr readVdbFile(const std::string& path) {
  ensureOpenVdbInitialized();
  if (!std::ifstream(path).good()) throwFileError(path, "cannot open the file (does it exist?)");
  try {
    openvdb::io::File file(path);
    file.open(false);  // read everything now: no memory mapping of a file that may change
    const openvdb::MetaMap::Ptr meta = file.getMetadata();
    if (const auto stamp = meta->getMetadata<openvdb::StringMetadata>(kSizeKey)) {
      const std::uintmax_t actual = std::filesystem::file_size(path);
      if (stamp->value() != sizeStamp(actual))
        throwFileError(path, "the file is truncated or damaged: it holds " + std::to_string(actual) +
                                 " bytes, but was written with " + std::to_string(std::stoull(stamp->value())));
    }
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    return grids;
  } catch (const openvdb::Exception& e) {
    throwFileError(path, std::string("not a readable .vdb file (truncated or corrupt?): ") + e.what());
  }
}

}  // namespace avatar
