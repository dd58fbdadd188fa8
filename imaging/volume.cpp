#include "avatar/imaging/volume.h"

#include <cmath>
#include <stdexcept>

namespace avatar {

std::string sampleTypeName(SampleType type) {
  switch (type) {
    case SampleType::UInt8:
      return "uint8";
    case SampleType::UInt16:
      return "uint16";
    case SampleType::Float32:
      return "float32";
  }
  return "float32";
}

SampleType sampleTypeFromName(const std::string& name) {
  if (name == "uint8") return SampleType::UInt8;
  if (name == "uint16") return SampleType::UInt16;
  if (name == "float32") return SampleType::Float32;
  throw std::invalid_argument("sample type '" + name + "' is not one of uint8, uint16, float32");
}

std::size_t sampleBytes(SampleType type) {
  return type == SampleType::UInt8 ? 1 : type == SampleType::UInt16 ? 2 : 4;
}

void validateVolume(const Volume& volume, const std::string& what) {
  if (volume.dims.minCoeff() <= 0)
    throw std::invalid_argument(what + ": dimensions must be positive");
  if (volume.values.size() !=
      std::size_t(volume.dims.x()) * std::size_t(volume.dims.y()) * std::size_t(volume.dims.z()))
    throw std::invalid_argument(what + ": the number of values does not match the dimensions");
  for (float v : volume.values)
    if (!std::isfinite(v)) throw std::invalid_argument(what + ": holds a value that is not finite");
}

}  // namespace avatar
