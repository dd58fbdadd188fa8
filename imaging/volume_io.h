// Reading and writing greyscale volumes: TIFF (one multi-page file, or a folder of 2-D slices
// sorted by name; 8-bit, 16-bit or 32-bit float samples) and raw binary with a text header.
//
// Raw header (`NAME.hdr`, `key = value` lines, '#' comments):
//   dims = NX NY NZ          voxels, x fastest in the data file
//   type = uint16            uint8 | uint16 | float32
//   byte_order = little      little | big
//   voxel_size_m = 1.47e-05  metres per voxel
//   data = NAME.raw          data file, relative to the header's folder
//
// TIFF files written here carry `voxel_size_m=...` in their ImageDescription tag; a TIFF
// without it (other tools' scans) needs the voxel size from the caller.
#pragma once

#include "avatar/imaging/volume.h"

#include <string>

namespace avatar {

/// Reads a volume from a .tif/.tiff file, a folder of .tif/.tiff slices, or a raw header
/// (.hdr). voxelSize_m > 0 overrides the file's voxel size; a volume whose voxel size is known
/// from neither throws naming the fix (--voxel-size). Every malformed input throws
/// std::runtime_error "<path>: <what>".
Volume readVolume(const std::string& path, double voxelSize_m = 0.0);

/// Writes by extension: .tif/.tiff (multi-page) or .hdr (header + NAME.raw beside it, little
/// endian), in volume.type (values are rounded and clamped to the type's range). Atomic: on
/// failure no file is left at path.
void writeVolume(const std::string& path, const Volume& volume);

Volume readTiffVolume(const std::string& fileOrFolder);
void writeTiffVolume(const std::string& path, const Volume& volume);
Volume readRawVolume(const std::string& headerPath);
void writeRawVolume(const std::string& headerPath, const Volume& volume);

}  // namespace avatar
