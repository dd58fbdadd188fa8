#include "avatar/imaging/volume_io.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace avatar;
namespace fs = std::filesystem;

namespace {

Volume rampVolume(SampleType type) {
  Volume v(Eigen::Vector3i(7, 5, 4), 14.7e-6);
  v.type = type;
  for (std::size_t s = 0; s < v.size(); ++s)
    v.values[s] = type == SampleType::Float32
                      ? 0.25f * float(s) - 3.5f
                      : float((s * 37) % (type == SampleType::UInt8 ? 256 : 65536));
  return v;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("avatar_volume_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("volumes round-trip through TIFF and raw files in every sample type", "[imaging]") {
  const fs::path dir = scratch("roundtrip");
  for (SampleType type : {SampleType::UInt8, SampleType::UInt16, SampleType::Float32}) {
    const Volume v = rampVolume(type);
    for (const std::string ext : {".tif", ".hdr"}) {
      const std::string path = (dir / ("v_" + sampleTypeName(type) + ext)).string();
      writeVolume(path, v);
      const Volume back = readVolume(path);
      CHECK(back.dims == v.dims);
      CHECK(back.type == type);
      CHECK(back.voxelSize_m == v.voxelSize_m);  // 17 digits in the header and the description
      CHECK(back.values == v.values);            // integers and floats exactly
    }
  }
}

TEST_CASE("a folder of TIFF slices reads as one volume, bad input names the file and the fix",
          "[imaging]") {
  const fs::path dir = scratch("slices");
  Volume v = rampVolume(SampleType::UInt16);
  for (int z = 0; z < v.dims.z(); ++z) {
    Volume slice(Eigen::Vector3i(v.dims.x(), v.dims.y(), 1), v.voxelSize_m);
    slice.type = v.type;
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i) slice.at(i, j, 0) = v.at(i, j, z);
    writeVolume((dir / ("slice_" + std::to_string(z) + ".tif")).string(), slice);
  }
  const Volume back = readVolume(dir.string());
  CHECK(back.dims == v.dims);
  CHECK(back.values == v.values);

  // Mixed slice sizes.
  Volume odd(Eigen::Vector3i(3, 3, 1), v.voxelSize_m);
  odd.type = SampleType::UInt16;
  writeVolume((dir / "slice_9.tif").string(), odd);
  CHECK_THROWS_WITH(readVolume(dir.string()),
                    Catch::Contains("mixed slice sizes") && Catch::Contains("slice_9.tif"));

  // A truncated TIFF.
  const fs::path whole = dir / "whole.tif";
  writeVolume(whole.string(), v);
  const fs::path cut = dir / "cut.tif";
  fs::copy_file(whole, cut);
  fs::resize_file(cut, fs::file_size(whole) / 2);
  CHECK_THROWS_WITH(readVolume(cut.string()), Catch::Contains("cut.tif"));

  // No voxel size anywhere: a raw header without it.
  const fs::path raw = dir / "novoxel.hdr";
  writeVolume(raw.string(), v);
  {
    std::ofstream h(raw);
    h << "dims = 7 5 4\ntype = uint16\ndata = novoxel.raw\n";
  }
  CHECK_THROWS_WITH(readVolume(raw.string()), Catch::Contains("--voxel-size"));
  CHECK(readVolume(raw.string(), 2e-5).voxelSize_m == 2e-5);
  // Header that promises more data than the file holds.
  {
    std::ofstream h(raw);
    h << "dims = 7 5 40\ntype = uint16\nvoxel_size_m = 1e-5\ndata = novoxel.raw\n";
  }
  CHECK_THROWS_WITH(readVolume(raw.string()),
                    Catch::Contains("novoxel.raw") && Catch::Contains("truncated"));
  // A failed write leaves nothing behind.
  const std::string bad = (dir / "bad.tif").string();
  Volume nan = v;
  nan.values[3] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS(writeVolume(bad, nan));
  CHECK_FALSE(fs::exists(bad));
}
