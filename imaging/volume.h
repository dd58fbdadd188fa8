// A greyscale 3-D image (an XRCT volume) in memory: float intensities, x fastest, with the
// physical voxel size beside them and the sample type it was read as (and is written back as).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace avatar {

/// How intensities are stored in a file. In memory they are always float: a Hostun-size scan
/// (750 x 750 x 1500) is 3.4 GB as float, so the pipeline keeps at most a few such copies.
enum class SampleType { UInt8, UInt16, Float32 };

std::string sampleTypeName(SampleType type);
/// "uint8" | "uint16" | "float32"; throws std::invalid_argument naming the accepted names.
SampleType sampleTypeFromName(const std::string& name);
std::size_t sampleBytes(SampleType type);

struct Volume {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< voxels along x, y, z
  std::vector<float> values;                       ///< dims.prod() intensities, x fastest
  double voxelSize_m = 0.0;                        ///< edge of one voxel; 0 = unknown
  SampleType type = SampleType::Float32;

  Volume() = default;
  Volume(const Eigen::Vector3i& dims_, double voxelSize, float fill = 0.f)
      : dims(dims_), values(std::size_t(dims_.prod()), fill), voxelSize_m(voxelSize) {}

  std::size_t size() const { return values.size(); }
  std::size_t linear(int i, int j, int k) const {
    return std::size_t(i) +
           std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * std::size_t(k));
  }
  bool contains(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z();
  }
  float at(int i, int j, int k) const { return values[linear(i, j, k)]; }
  float& at(int i, int j, int k) { return values[linear(i, j, k)]; }
  /// |grad I|^2 by central differences at an interior voxel ((intensity per voxel)^2).
  float centralGradient2(int i, int j, int k) const {
    const float gx = 0.5f * (at(i + 1, j, k) - at(i - 1, j, k));
    const float gy = 0.5f * (at(i, j + 1, k) - at(i, j - 1, k));
    const float gz = 0.5f * (at(i, j, k + 1) - at(i, j, k - 1));
    return gx * gx + gy * gy + gz * gz;
  }
};

/// Integer labels on the same voxels as a Volume (0 = void or background).
struct LabelField {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<int32_t> labels;
  std::size_t linear(int i, int j, int k) const {
    return std::size_t(i) +
           std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * std::size_t(k));
  }
};

/// Throws std::invalid_argument naming `what` when the volume's values do not match its
/// dimensions, a dimension is not positive or a value is not finite.
void validateVolume(const Volume& volume, const std::string& what);

}  // namespace avatar
