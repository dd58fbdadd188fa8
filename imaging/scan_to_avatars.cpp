#include "avatar/imaging/scan_to_avatars.h"

#include "avatar/imaging/contact_splits.h"
#include "avatar/imaging/distance_transform.h"
#include "avatar/imaging/grain_intensity.h"
#include "avatar/imaging/image_filters.h"
#include "avatar/vdb/atomic_file.h"
#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/level_set_mesh.h"
#include "avatar/vdb/mass_properties.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <ostream>
#include <stdexcept>

namespace avatar {

ImagingResult scanToAvatars(const Volume& volume, const ImagingOptions& options) {
  return scanToAvatars(Volume(volume), options);
}

ImagingResult scanToAvatars(Volume&& scan, const ImagingOptions& options) {
  validateVolume(scan, "scan");
  if (!(scan.voxelSize_m > 0.0))
    throw std::invalid_argument("scan: voxel size unknown (give --voxel-size in metres)");
  ImagingResult result;
  result.voxelSize_m = scan.voxelSize_m;
  Volume filtered = std::move(scan);  // denoised in place: one full copy fewer
  const Volume& volume = filtered;    // dimensions and voxel size
  gaussianSmooth(filtered, options.denoiseSigma_vox);
  result.otsu = otsuThreshold(filtered.values);
  result.phases.grainMean = result.otsu.brightMode;
  result.phases.voidMean = result.otsu.darkMode;
  std::vector<uint8_t> mask(filtered.size());
  for (std::size_t s = 0; s < mask.size(); ++s)
    mask[s] = filtered.values[s] > result.otsu.threshold;
  std::vector<float> d2 = squaredDistanceTransform(mask, volume.dims);
  result.labels = watershedGrains(mask, d2, volume.dims, options.watershed);
  mask = {};
  std::vector<GrainBox> boxes;
  {
    const Eigen::Vector3i n = volume.dims;
    for (int k = 0; k < n.z(); ++k)
      for (int j = 0; j < n.y(); ++j)
        for (int i = 0; i < n.x(); ++i) {
          const int32_t l = result.labels.labels[result.labels.linear(i, j, k)];
          if (l == 0) continue;
          if (std::size_t(l) > boxes.size()) boxes.resize(std::size_t(l));
          GrainBox& b = boxes[std::size_t(l) - 1];
          const Eigen::Vector3i c(i, j, k);
          b.lo = b.lo.cwiseMin(c);
          b.hi = b.hi.cwiseMax(c);
        }
  }
  if (boxes.empty())
    throw std::invalid_argument(
        "scan: no grain found (the image has no bright phase large enough)");
  result.phases.edgeBlur_vox = options.edgeBlur_vox > 0.0
                                   ? options.edgeBlur_vox
                                   : estimateEdgeBlur_vox(filtered, result.phases);
  const std::vector<float> intensity =
      options.ownGrainIntensity ? grainIntensities(filtered, result.labels, d2, boxes, result.phases)
                                : std::vector<float>(boxes.size(), result.phases.grainMean);
  d2 = {};
  // With each grain's own contrast the blur is measured again, unless it was given.
  if (options.ownGrainIntensity && !(options.edgeBlur_vox > 0.0))
    result.phases.edgeBlur_vox =
        estimateEdgeBlurOfGrains_vox(filtered, result.labels, boxes, intensity, result.phases);
  result.splits = contactSplits(filtered, result.labels, result.phases, &intensity);
  const std::vector<ContactSplit>& splits = result.splits;
  std::vector<std::vector<const ContactSplit*>> splitsOf(boxes.size());
  for (const ContactSplit& c : splits) {
    splitsOf[std::size_t(c.first) - 1].push_back(&c);
    splitsOf[std::size_t(c.second) - 1].push_back(&c);
  }
  if (options.progress)
    *options.progress << "imaging: " << boxes.size() << " grains, Otsu threshold "
                      << result.otsu.threshold << ", edge blur " << result.phases.edgeBlur_vox
                      << " voxels\n";
  AvatarOptions avatarOptions = options.avatar;
  avatarOptions.material.voxelSize_m = volume.voxelSize_m;
  std::vector<ImagedGrain> grains(boxes.size());
  std::vector<uint8_t> found(boxes.size(), 0);
  std::atomic<std::size_t> done{0};
  std::mutex progressMutex;
  tbb::parallel_for(std::size_t(0), boxes.size(), [&](std::size_t g) {
    const int32_t label = int32_t(g) + 1;
    const DenseSdf phi = grainLevelSet(filtered, result.labels, label, boxes[g].lo, boxes[g].hi,
                                       result.phases.withGrainMean(intensity[g]), options.surface,
                                       &splitsOf[g]);
    const TriangleMesh mesh = zeroLevelSetMesh(*floatGridFromDense(phi, 3.f));
    // The frame (centroid, principal axes) from the level set itself: a mesh-to-volume pass
    // fewer than makeMeshAvatar (those passes were 60 % of the pipeline's time).
    const MassProperties frame = computeMassProperties(phi);
    if (mesh.triangles.size() >= 8 && frame.volume_vox3 > 0.0) {
      FramePose pose;
      ImagedGrain& out = grains[g];
      out.label = label;
      out.intensity = intensity[g];
      out.shape = shapeStatistics(mesh);
      out.grain.avatar =
          makeMeshAvatarInFrame(mesh, FramePose{frame.centroid_vox, frame.principalAxes}, avatarOptions, &pose);
      out.grain.position_m = pose.centroid_vox * volume.voxelSize_m;
      out.grain.orientation = Eigen::Quaterniond(pose.axes);
      found[g] = 1;
    }
    const std::size_t d = ++done;
    if (options.progress && (d * 10 / boxes.size()) != ((d - 1) * 10 / boxes.size())) {
      std::lock_guard<std::mutex> lock(progressMutex);
      *options.progress << "imaging: " << d << " / " << boxes.size() << " grains\n";
    }
  });
  for (std::size_t g = 0; g < grains.size(); ++g)
    if (found[g]) result.grains.push_back(std::move(grains[g]));
  if (result.grains.empty()) throw std::invalid_argument("scan: no grain surface found");
  if (options.keepFilteredImage) result.filtered = std::move(filtered);
  return result;
}

void writeGrainTable(const std::string& path, const std::vector<ImagedGrain>& grains,
                     double voxelSize_m) {
  writeTextAtomically(path, 9, [&](std::ostream& out) {
    out << "id,x_m,y_m,z_m,qw,qx,qy,qz,volume_m3,equivalent_diameter_m,L_m,I_m,S_m,sphericity,"
           "convexity,intensity\n";
    const double v3 = voxelSize_m * voxelSize_m * voxelSize_m;
    for (const ImagedGrain& g : grains) {
      const auto& p = g.grain.position_m;
      const auto& q = g.grain.orientation;
      const double volume = g.grain.avatar->volume_vox3() * v3;
      out << g.label << "," << p.x() << "," << p.y() << "," << p.z() << "," << q.w() << "," << q.x()
          << "," << q.y() << "," << q.z() << "," << volume << "," << std::cbrt(6.0 * volume / M_PI)
          << "," << g.shape.L * voxelSize_m << "," << g.shape.I * voxelSize_m << ","
          << g.shape.S * voxelSize_m << "," << g.shape.sphericity << "," << g.shape.convexity
          << "," << g.intensity << "\n";
    }
  });
}

}  // namespace avatar
