#include "avatar/dem/plot/png_writer.h"

#include "avatar/vdb/atomic_file.h"

#include <zlib.h>

#include <fstream>
#include <stdexcept>

namespace avatar::plot {

namespace {

void appendBigEndian32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

// A chunk is length, type, data, then the CRC-32 of type and data.
void appendChunk(std::vector<unsigned char>& out, const char (&type)[5],
                 const std::vector<unsigned char>& data) {
  appendBigEndian32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t typeStart = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + typeStart, static_cast<uInt>(out.size() - typeStart));
  appendBigEndian32(out, static_cast<std::uint32_t>(crc));
}

// Filter type 0 (None) on every row: chart images are mostly flat colour, which deflate already
// compresses well, and the encoder stays trivially correct.
std::vector<unsigned char> scanlines(const Image& image) {
  std::vector<unsigned char> raw;
  raw.reserve(static_cast<std::size_t>(image.height()) * (1 + 3 * image.width()));
  for (int y = 0; y < image.height(); ++y) {
    raw.push_back(0);
    for (int x = 0; x < image.width(); ++x) {
      const Rgb& p = image.at(x, y);
      raw.insert(raw.end(), {p.r, p.g, p.b});
    }
  }
  return raw;
}

std::vector<unsigned char> deflate(const std::vector<unsigned char>& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> packed(size);
  if (compress2(packed.data(), &size, raw.data(), static_cast<uLong>(raw.size()),
                Z_BEST_COMPRESSION) != Z_OK) {
    throw std::runtime_error("PNG: zlib compress2 failed");
  }
  packed.resize(size);
  return packed;
}

}  // namespace

std::vector<unsigned char> encodePng(const Image& image) {
  std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<unsigned char> header;
  appendBigEndian32(header, static_cast<std::uint32_t>(image.width()));
  appendBigEndian32(header, static_cast<std::uint32_t>(image.height()));
  // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
  header.insert(header.end(), {8, 2, 0, 0, 0});
  appendChunk(out, "IHDR", header);
  appendChunk(out, "IDAT", deflate(scanlines(image)));
  appendChunk(out, "IEND", {});
  return out;
}

void writePng(const std::string& path, const Image& image) {
  const std::vector<unsigned char> bytes = encodePng(image);
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throwFileError(path, "cannot open for writing (check the folder exists)");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throwFileError(path, "write failed (disk full?)");
  });
}

}  // namespace avatar::plot
