#include "avatar/imaging/volume_io.h"

#include "avatar/vdb/atomic_file.h"

#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace avatar {

namespace {

namespace fs = std::filesystem;

bool hasExtension(const std::string& path, std::initializer_list<const char*> extensions) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* e : extensions)
    if (ext == e) return true;
  return false;
}

// libtiff reports through C callbacks: keep the last message to put into our exception.
thread_local std::string tiffMessage;
void captureTiffError(const char* module, const char* fmt, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof(buffer), fmt, ap);
  tiffMessage = std::string(module ? module : "libtiff") + ": " + buffer;
}
void ignoreTiffWarning(const char*, const char*, va_list) {}

struct TiffHandlers {
  TiffHandlers() {
    TIFFSetErrorHandler(captureTiffError);
    TIFFSetWarningHandler(ignoreTiffWarning);
    tiffMessage.clear();
  }
};

struct TiffCloser {
  TIFF* tif;
  ~TiffCloser() {
    if (tif) TIFFClose(tif);
  }
};

float clampToType(float v, SampleType type) {
  if (type == SampleType::Float32) return v;
  const float hi = type == SampleType::UInt8 ? 255.f : 65535.f;
  return std::clamp(std::round(v), 0.f, hi);
}

double voxelSizeFromDescription(TIFF* tif) {
  char* description = nullptr;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &description) || !description) return 0.0;
  const char* key = std::strstr(description, "voxel_size_m=");
  if (!key) return 0.0;
  return std::strtod(key + std::strlen("voxel_size_m="), nullptr);
}

// Appends the pages of one TIFF file to `volume` (slices along z); the first page sets x, y.
void appendTiffPages(const std::string& path, Volume& volume, bool& first) {
  TiffHandlers handlers;
  TiffCloser file{TIFFOpen(path.c_str(), "r")};
  if (!file.tif) throwFileError(path, "not a readable TIFF file (" + tiffMessage + ")");
  do {
    uint32_t width = 0, height = 0;
    uint16_t bits = 0, samples = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    TIFFGetField(file.tif, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(file.tif, TIFFTAG_IMAGELENGTH, &height);
    TIFFGetFieldDefaulted(file.tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(file.tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
    TIFFGetFieldDefaulted(file.tif, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetFieldDefaulted(file.tif, TIFFTAG_PLANARCONFIG, &planar);
    if (samples != 1)
      throwFileError(
          path, "has " + std::to_string(samples) + " samples per pixel; a greyscale scan has 1");
    SampleType type;
    if (bits == 8 && format == SAMPLEFORMAT_UINT)
      type = SampleType::UInt8;
    else if (bits == 16 && format == SAMPLEFORMAT_UINT)
      type = SampleType::UInt16;
    else if (bits == 32 && format == SAMPLEFORMAT_IEEEFP)
      type = SampleType::Float32;
    else
      throwFileError(path, "has " + std::to_string(bits) + "-bit samples of format " +
                               std::to_string(format) +
                               "; supported: 8-bit and 16-bit unsigned, 32-bit float");
    if (first) {
      volume.dims = Eigen::Vector3i(int(width), int(height), 0);
      volume.type = type;
      volume.voxelSize_m = voxelSizeFromDescription(file.tif);
      first = false;
    } else if (int(width) != volume.dims.x() || int(height) != volume.dims.y()) {
      throwFileError(path, "slice " + std::to_string(volume.dims.z()) + " is " +
                               std::to_string(width) + " x " + std::to_string(height) +
                               ", the first slice " + std::to_string(volume.dims.x()) + " x " +
                               std::to_string(volume.dims.y()) + ": mixed slice sizes");
    } else if (type != volume.type) {
      throwFileError(path,
                     "slice " + std::to_string(volume.dims.z()) + " has a different sample type");
    }
    const std::size_t rowBytes = std::size_t(width) * sampleBytes(type);
    std::vector<unsigned char> row(
        std::max<std::size_t>(rowBytes, std::size_t(TIFFScanlineSize(file.tif))));
    const std::size_t base = volume.values.size();
    volume.values.resize(base + std::size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y) {
      if (TIFFReadScanline(file.tif, row.data(), y, 0) < 0)
        throwFileError(path, "slice " + std::to_string(volume.dims.z()) + " row " +
                                 std::to_string(y) +
                                 " cannot be read (truncated or corrupt: " + tiffMessage + ")");
      float* out = volume.values.data() + base + std::size_t(y) * width;
      for (uint32_t x = 0; x < width; ++x) {
        if (type == SampleType::UInt8)
          out[x] = float(row[x]);
        else if (type == SampleType::UInt16) {
          uint16_t v;
          std::memcpy(&v, row.data() + 2 * x, 2);
          out[x] = float(v);
        } else {
          std::memcpy(out + x, row.data() + 4 * std::size_t(x), 4);
        }
      }
    }
    volume.dims.z() += 1;
  } while (TIFFReadDirectory(file.tif));
  if (!tiffMessage.empty()) throwFileError(path, "corrupt TIFF directory (" + tiffMessage + ")");
}

std::string readHeaderValue(const std::map<std::string, std::string>& keys, const std::string& path,
                            const std::string& key) {
  const auto it = keys.find(key);
  if (it == keys.end()) throwFileError(path, "missing '" + key + " = ...' line");
  return it->second;
}

}  // namespace

Volume readTiffVolume(const std::string& fileOrFolder) {
  Volume volume;
  bool first = true;
  if (fs::is_directory(fileOrFolder)) {
    std::vector<std::string> slices;
    for (const auto& entry : fs::directory_iterator(fileOrFolder))
      if (entry.is_regular_file() && hasExtension(entry.path().string(), {".tif", ".tiff"}))
        slices.push_back(entry.path().string());
    if (slices.empty()) throwFileError(fileOrFolder, "folder holds no .tif or .tiff slices");
    std::sort(slices.begin(), slices.end());
    for (const auto& s : slices) appendTiffPages(s, volume, first);
  } else {
    if (!fs::exists(fileOrFolder)) throwFileError(fileOrFolder, "no such file or folder");
    appendTiffPages(fileOrFolder, volume, first);
  }
  return volume;
}

void writeTiffVolume(const std::string& path, const Volume& volume) {
  validateVolume(volume, path);
  writeFileAtomically(path, [&](const std::string& tmp) {
    TiffHandlers handlers;
    TiffCloser file{TIFFOpen(tmp.c_str(), "w8")};  // BigTIFF: Hostun-size scans pass 4 GB
    if (!file.tif) throwFileError(path, "cannot be opened for writing (" + tiffMessage + ")");
    const uint16_t bits = uint16_t(8 * sampleBytes(volume.type));
    const uint16_t format =
        volume.type == SampleType::Float32 ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT;
    std::ostringstream description;
    description.precision(17);
    description << "avatar volume voxel_size_m=" << volume.voxelSize_m;
    const std::string descriptionText = description.str();
    const int nx = volume.dims.x(), ny = volume.dims.y();
    std::vector<unsigned char> row(std::size_t(nx) * sampleBytes(volume.type));
    for (int z = 0; z < volume.dims.z(); ++z) {
      TIFFSetField(file.tif, TIFFTAG_IMAGEWIDTH, uint32_t(nx));
      TIFFSetField(file.tif, TIFFTAG_IMAGELENGTH, uint32_t(ny));
      TIFFSetField(file.tif, TIFFTAG_BITSPERSAMPLE, bits);
      TIFFSetField(file.tif, TIFFTAG_SAMPLESPERPIXEL, uint16_t(1));
      TIFFSetField(file.tif, TIFFTAG_SAMPLEFORMAT, format);
      TIFFSetField(file.tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
      TIFFSetField(file.tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
      TIFFSetField(file.tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
      TIFFSetField(file.tif, TIFFTAG_ROWSPERSTRIP, uint32_t(1));
      TIFFSetField(file.tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
      TIFFSetField(file.tif, TIFFTAG_PAGENUMBER, uint16_t(z), uint16_t(volume.dims.z()));
      TIFFSetField(file.tif, TIFFTAG_IMAGEDESCRIPTION, descriptionText.c_str());
      for (int y = 0; y < ny; ++y) {
        const float* in = volume.values.data() + volume.linear(0, y, z);
        for (int x = 0; x < nx; ++x) {
          const float v = clampToType(in[x], volume.type);
          if (volume.type == SampleType::UInt8)
            row[std::size_t(x)] = static_cast<unsigned char>(v);
          else if (volume.type == SampleType::UInt16) {
            const uint16_t u = uint16_t(v);
            std::memcpy(row.data() + 2 * x, &u, 2);
          } else {
            std::memcpy(row.data() + 4 * std::size_t(x), &v, 4);
          }
        }
        if (TIFFWriteScanline(file.tif, row.data(), uint32_t(y), 0) < 0)
          throwFileError(path, "write failed (" + tiffMessage + ")");
      }
      if (!TIFFWriteDirectory(file.tif)) throwFileError(path, "write failed (" + tiffMessage + ")");
    }
  });
}

Volume readRawVolume(const std::string& headerPath) {
  std::ifstream in(headerPath);
  if (!in) throwFileError(headerPath, "cannot be opened");
  std::map<std::string, std::string> keys;
  std::string line;
  int lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throwFileError(headerPath, "line " + std::to_string(lineNumber) + " is not 'key = value'");
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    keys[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  Volume volume;
  {
    std::istringstream dims(readHeaderValue(keys, headerPath, "dims"));
    long long n[3] = {0, 0, 0};
    if (!(dims >> n[0] >> n[1] >> n[2]) || std::min({n[0], n[1], n[2]}) <= 0 ||
        std::max({n[0], n[1], n[2]}) > std::numeric_limits<int>::max())
      throwFileError(headerPath, "dims must be three positive integers (NX NY NZ)");
    volume.dims = Eigen::Vector3i(int(n[0]), int(n[1]), int(n[2]));
  }
  try {
    volume.type = sampleTypeFromName(readHeaderValue(keys, headerPath, "type"));
  } catch (const std::invalid_argument& e) {
    throwFileError(headerPath, std::string("type: ") + e.what());
  }
  const std::string order = keys.count("byte_order") ? keys["byte_order"] : "little";
  if (order != "little" && order != "big")
    throwFileError(headerPath, "byte_order must be little or big");
  if (keys.count("voxel_size_m")) {
    char* end = nullptr;
    volume.voxelSize_m = std::strtod(keys["voxel_size_m"].c_str(), &end);
    if (*end != '\0' || !(volume.voxelSize_m > 0.0) || !std::isfinite(volume.voxelSize_m))
      throwFileError(headerPath, "voxel_size_m must be a positive number of metres");
  }
  const fs::path data =
      fs::path(headerPath).parent_path() / readHeaderValue(keys, headerPath, "data");
  const std::size_t count =
      std::size_t(volume.dims.x()) * std::size_t(volume.dims.y()) * std::size_t(volume.dims.z());
  const std::size_t bytes = sampleBytes(volume.type);
  std::error_code ec;
  const auto fileSize = fs::file_size(data, ec);
  if (ec) throwFileError(data.string(), "cannot be read (named by " + headerPath + ")");
  if (fileSize != count * bytes)
    throwFileError(data.string(), "holds " + std::to_string(fileSize) +
                                      " bytes; the header's dims and type need " +
                                      std::to_string(count * bytes) +
                                      " (truncated, or the header is wrong)");
  std::ifstream raw(data, std::ios::binary);
  volume.values.resize(count);
  const bool swap = (order == "big");
  std::vector<unsigned char> buffer(std::size_t(1) << 20);
  std::size_t done = 0;
  while (done < count) {
    const std::size_t n = std::min(count - done, buffer.size() / bytes);
    if (!raw.read(reinterpret_cast<char*>(buffer.data()), std::streamsize(n * bytes)))
      throwFileError(data.string(), "read failed");
    for (std::size_t s = 0; s < n; ++s) {
      unsigned char* p = buffer.data() + s * bytes;
      if (swap) std::reverse(p, p + bytes);
      float v;
      if (volume.type == SampleType::UInt8)
        v = float(p[0]);
      else if (volume.type == SampleType::UInt16) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        v = float(u);
      } else {
        std::memcpy(&v, p, 4);
      }
      volume.values[done + s] = v;
    }
    done += n;
  }
  return volume;
}

void writeRawVolume(const std::string& headerPath, const Volume& volume) {
  validateVolume(volume, headerPath);
  const fs::path header(headerPath);
  const std::string dataName = header.stem().string() + ".raw";
  const std::string dataPath = (header.parent_path() / dataName).string();
  writeFileAtomically(dataPath, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throwFileError(dataPath, "cannot be opened for writing");
    const std::size_t bytes = sampleBytes(volume.type);
    std::vector<unsigned char> buffer;
    buffer.reserve(std::size_t(1) << 20);
    for (std::size_t s = 0; s < volume.values.size(); ++s) {
      const float v = clampToType(volume.values[s], volume.type);
      unsigned char b[4];
      if (volume.type == SampleType::UInt8)
        b[0] = static_cast<unsigned char>(v);
      else if (volume.type == SampleType::UInt16) {
        const uint16_t u = uint16_t(v);
        std::memcpy(b, &u, 2);
      } else {
        std::memcpy(b, &v, 4);
      }
      buffer.insert(buffer.end(), b, b + bytes);
      if (buffer.size() >= (std::size_t(1) << 20)) {
        out.write(reinterpret_cast<const char*>(buffer.data()), std::streamsize(buffer.size()));
        buffer.clear();
      }
    }
    out.write(reinterpret_cast<const char*>(buffer.data()), std::streamsize(buffer.size()));
    if (!out) throwFileError(dataPath, "write failed");
  });
  writeTextAtomically(headerPath, 17, [&](std::ostream& out) {
    out << "# avatar raw volume header\n"
        << "dims = " << volume.dims.x() << " " << volume.dims.y() << " " << volume.dims.z() << "\n"
        << "type = " << sampleTypeName(volume.type) << "\n"
        << "byte_order = little\n"
        << "voxel_size_m = " << volume.voxelSize_m << "\n"
        << "data = " << dataName << "\n";
  });
}

Volume readVolume(const std::string& path, double voxelSize_m) {
  Volume volume;
  if (hasExtension(path, {".hdr"}))
    volume = readRawVolume(path);
  else if (hasExtension(path, {".tif", ".tiff"}) || fs::is_directory(path))
    volume = readTiffVolume(path);
  else
    throwFileError(path,
                   "unknown volume format: give a .tif/.tiff file, a folder of TIFF slices or a "
                   "raw .hdr header");
  if (voxelSize_m > 0.0) volume.voxelSize_m = voxelSize_m;
  if (!(volume.voxelSize_m > 0.0) || !std::isfinite(volume.voxelSize_m))
    throwFileError(path,
                   "voxel size unknown: the file does not record it; give it in metres "
                   "(--voxel-size 14.7e-6)");
  for (float v : volume.values)
    if (!std::isfinite(v))
      throwFileError(path, "holds a value that is not finite (NaN or infinity)");
  return volume;
}

void writeVolume(const std::string& path, const Volume& volume) {
  if (hasExtension(path, {".hdr"}))
    writeRawVolume(path, volume);
  else if (hasExtension(path, {".tif", ".tiff"}))
    writeTiffVolume(path, volume);
  else
    throwFileError(path, "unknown volume format: the name must end in .tif, .tiff or .hdr");
}

}  // namespace avatar
