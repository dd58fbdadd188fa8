// PNG output for Image: 8-bit RGB, deflate-compressed with zlib, written atomically so that a
// figure on disk is always complete.
#pragma once

#include "avatar/dem/plot/raster.h"

#include <string>
#include <vector>

namespace avatar::plot {

/// The complete PNG file (signature, IHDR, one IDAT, IEND) for `image`.
std::vector<unsigned char> encodePng(const Image& image);
/// Writes encodePng(image) to `path` via a temporary file and a rename; throws
/// std::runtime_error("<path>: ...") when the file cannot be written, leaving no file behind.
void writePng(const std::string& path, const Image& image);

}  // namespace avatar::plot
