#include "avatar/imaging/synthetic_scan.h"

#include "avatar/imaging/image_filters.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace avatar {

namespace {

constexpr double kHalfDiagonal = 0.8660254037844386;  // sqrt(3) / 2

double coverageOfCell(const std::function<double(const Eigen::Vector3d&)>& phi,
                      const Eigen::Vector3d& centre, double edge, int levels) {
  const double p = phi(centre);
  if (p >= kHalfDiagonal * edge) return 0.0;
  if (p <= -kHalfDiagonal * edge) return 1.0;
  if (levels == 0)
    return std::clamp(0.5 - p / edge, 0.0, 1.0);  // plane through the centre, normal along an axis
  double sum = 0.0;
  const double q = 0.25 * edge;
  for (int c = 0; c < 8; ++c)
    sum += coverageOfCell(
        phi, centre + Eigen::Vector3d((c & 1) ? q : -q, (c & 2) ? q : -q, (c & 4) ? q : -q),
        0.5 * edge, levels - 1);
  return sum / 8.0;
}

uint64_t splitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

double voxelCoverage(const std::function<double(const Eigen::Vector3d&)>& phi_vox,
                     const Eigen::Vector3d& centre, int subdivisions) {
  return coverageOfCell(phi_vox, centre, 1.0, std::max(0, subdivisions));
}

Volume renderScan(const std::vector<ScanObject>& objects, const ScanGeometry& geometry,
                  const ScanOptions& options) {
  if (geometry.dims.minCoeff() <= 0)
    throw std::invalid_argument("scan geometry: dimensions must be positive");
  if (!(geometry.voxelSize_m > 0.0))
    throw std::invalid_argument("scan geometry: voxel_size_m must be positive");
  Volume fraction(geometry.dims, geometry.voxelSize_m, 0.f);
  const Eigen::Vector3i n = geometry.dims;
  // Objects one after the other, voxels of one object in parallel (slabs along z do not overlap).
  for (const ScanObject& object : objects) {
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, int(std::floor(object.bounds_vox.min()[a])) - 1);
      hi[a] = std::min(n[a] - 1, int(std::ceil(object.bounds_vox.max()[a])) + 1);
    }
    if ((hi - lo).minCoeff() < 0) continue;
    tbb::parallel_for(lo.z(), hi.z() + 1, [&](int k) {
      const ScanObject::Phi phi = object.newSampler ? object.newSampler() : object.phi_vox;
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const double c = voxelCoverage(phi, Eigen::Vector3d(i, j, k), options.subdivisions);
          if (c > 0.0) {
            float& f = fraction.at(i, j, k);
            f = std::min(1.f, f + float(c * object.attenuation));
          }
        }
    });
  }
  gaussianSmooth(fraction, options.psfSigma_vox);
  const float contrast = options.grainIntensity - options.voidIntensity;
  for (float& v : fraction.values) v = options.voidIntensity + contrast * v;
  if (options.noiseFraction > 0.0)
    addGaussianNoise(fraction, options.noiseFraction * std::abs(contrast), options.seed);
  fraction.type = options.type;
  return fraction;
}

ScanGeometry scanGeometryAround(const std::vector<PlacedGrain>& grains, double voxelSize_m,
                                double margin_vox) {
  Eigen::AlignedBox3d box;
  for (const PlacedGrain& g : grains) {
    const double reach = g.avatar->boundingRadius_m() + margin_vox * voxelSize_m;
    box.extend((g.position_m.array() - reach).matrix());
    box.extend((g.position_m.array() + reach).matrix());
  }
  ScanGeometry geometry;
  geometry.voxelSize_m = voxelSize_m;
  geometry.origin_m = box.min();
  geometry.dims = (box.sizes() / voxelSize_m).array().ceil().cast<int>() + 1;
  return geometry;
}

std::vector<ScanObject> scanObjects(const std::vector<PlacedGrain>& grains,
                                    const ScanGeometry& geometry) {
  std::vector<ScanObject> objects;
  objects.reserve(grains.size());
  const double vs = geometry.voxelSize_m;
  for (const PlacedGrain& g : grains) {
    const AvatarPtr avatar = g.avatar;
    const double va = avatar->voxelSize_m();
    const Eigen::Matrix3d toFrame = g.orientation.conjugate().toRotationMatrix() * (vs / va);
    const Eigen::Vector3d centre = (g.position_m - geometry.origin_m) / vs;
    ScanObject o;
    const double scale = va / vs;
    o.phi_vox = [avatar, toFrame, centre, scale](const Eigen::Vector3d& index) {
      const Eigen::Vector3d m = toFrame * (index - centre);
      return double(avatar->sampleFrame(float(m.x()), float(m.y()), float(m.z())).phi) * scale;
    };
    // The same values through one cached accessor per slab: sampleFrame resolves the stencil's
    // 8 sub-bricks afresh for each of the ~10 samples a surface voxel's subdivision takes.
    o.newSampler = [avatar, toFrame, centre, scale]() -> ScanObject::Phi {
      const auto accessor = std::make_shared<SparseSdf::GrainAccessor>(avatar->field());
      return [accessor, avatar, toFrame, centre, scale](const Eigen::Vector3d& index) {
        return double(avatar->sampleFrame(*accessor, toFrame * (index - centre)).phi) * scale;
      };
    };
    const double r = avatar->boundingRadius_m() / vs + 1.0;
    o.bounds_vox = Eigen::AlignedBox3d(centre.array() - r, centre.array() + r);
    objects.push_back(std::move(o));
  }
  return objects;
}

ScanObject sphereObject(const Eigen::Vector3d& centre_vox, double radius_vox) {
  ScanObject o;
  o.phi_vox = [centre_vox, radius_vox](const Eigen::Vector3d& x) {
    return (x - centre_vox).norm() - radius_vox;
  };
  o.bounds_vox =
      Eigen::AlignedBox3d(centre_vox.array() - radius_vox, centre_vox.array() + radius_vox);
  return o;
}

void addGaussianNoise(Volume& volume, double sigma, uint32_t seed) {
  const uint64_t key = splitMix64(uint64_t(seed) << 32 | 0x5eedu);
  tbb::parallel_for(
      std::size_t(0), volume.values.size(), std::size_t(1) << 16, [&](std::size_t start) {
        const std::size_t end = std::min(volume.values.size(), start + (std::size_t(1) << 16));
        for (std::size_t s = start; s < end; ++s) {
          const uint64_t h = splitMix64(key ^ s);
          const double u1 = (double(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
          const double u2 = double(splitMix64(h) >> 11) * (1.0 / 9007199254740992.0);
          volume.values[s] +=
              float(sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2));
        }
      });
}

}  // namespace avatar
