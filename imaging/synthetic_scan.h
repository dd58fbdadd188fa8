// Synthetic XRCT: the ground truth for testing the imaging pipeline. Objects (placed avatars or
// analytic shapes) are rendered with their partial volume per voxel, then blurred by a Gaussian
// point-spread function and given Gaussian noise, as the kalisphera tool does for spheres.
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/imaging/volume.h"

#include <Eigen/Geometry>

#include <functional>
#include <vector>

namespace avatar {

/// Where the image sits in the world: voxel (i, j, k) has its centre at origin_m + (i, j, k) *
/// voxelSize_m.
struct ScanGeometry {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  double voxelSize_m = 0.0;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
};

struct ScanOptions {
  float grainIntensity = 1.f;
  float voidIntensity = 0.f;
  double psfSigma_vox = 0.0;   ///< standard deviation of the Gaussian point-spread function, voxels
  double noiseFraction = 0.0;  ///< noise standard deviation as a fraction of |grain - void|
  uint32_t seed = 1;  ///< seeds the noise (the same seed gives the same image on any thread count)
  /// Voxels cut by a surface are split in 8 this many times; the finest cells use the plane
  /// through their centre. 3 levels: the volume of a D = 20 sphere is exact to ~1e-5.
  int subdivisions = 3;
  SampleType type = SampleType::Float32;  ///< the type the volume is written as
};

/// One object to render: its signed distance in image voxel coordinates (negative inside; it
/// must never exceed the true distance, a lower bound far away is fine) and a box holding it.
struct ScanObject {
  using Phi = std::function<double(const Eigen::Vector3d& index)>;
  Phi phi_vox;
  /// Optional: makes a sampler of the same phi for one thread's use, with its own cache (an
  /// avatar's accessor). renderScan calls it once per task; phi_vox is used where it is empty.
  std::function<Phi()> newSampler;
  Eigen::AlignedBox3d bounds_vox;
  /// Its intensity as a fraction of ScanOptions' grain-void contrast: real sands mix minerals of
  /// different X-ray attenuation (quartz, feldspar, mica), so grains differ in brightness.
  double attenuation = 1.0;
};

/// Fraction of the unit voxel centred at `centre` that lies inside phi < 0.
double voxelCoverage(const std::function<double(const Eigen::Vector3d&)>& phi_vox,
                     const Eigen::Vector3d& centre, int subdivisions);

/// Renders objects (coverage times attenuation, summed where objects touch, clamped to 1), then
/// blur, then noise.
Volume renderScan(const std::vector<ScanObject>& objects, const ScanGeometry& geometry,
                  const ScanOptions& options);

/// A scan of voxelSize_m holding every grain with margin_vox voxels to spare on each side.
ScanGeometry scanGeometryAround(const std::vector<PlacedGrain>& grains, double voxelSize_m,
                                double margin_vox);

/// Placed grains (world metres, any avatar voxel size) as scan objects in `geometry`'s voxels.
std::vector<ScanObject> scanObjects(const std::vector<PlacedGrain>& grains,
                                    const ScanGeometry& geometry);

/// A sphere of radius radius_vox centred at centre_vox (image voxel coordinates).
ScanObject sphereObject(const Eigen::Vector3d& centre_vox, double radius_vox);

/// Adds Gaussian noise of standard deviation sigma, from a counter-based generator keyed by the
/// voxel index and seed (independent of thread count).
void addGaussianNoise(Volume& volume, double sigma, uint32_t seed);

}  // namespace avatar
