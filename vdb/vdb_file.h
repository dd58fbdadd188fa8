// Reading and writing .vdb files with two guarantees OpenVDB does not give by itself: a write
// appears whole or not at all, and a truncated file is recognised before any grid is read.
// (OpenVDB reading a truncated file can take many seconds and several GB of memory while it
// decodes garbage block sizes.) The file metadata "file_bytes" holds the file's own length.
#pragma once

#include <openvdb/openvdb.h>

#include <string>

namespace avatar {

/// Writes the grids (blosc-compressed) atomically, stamped with their total length.
void writeVdbFile(const std::string& path, const openvdb::GridPtrVec& grids);

/// Reads all grids. Throws std::runtime_error naming the file when it cannot be opened, is not a
/// .vdb file, or is shorter than its stamp says (files from other tools carry no stamp).
openvdb::GridPtrVecPtr readVdbFile(const std::string& path);

}  // namespace avatar
