// avatar image | scan | track: the LS-imaging verbs (XRCT volume -> avatars, specimen ->
// synthetic XRCT, two stations -> grain kinematics and contacts).
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/specimen_folder.h"
#include "avatar/imaging/grain_tracking.h"
#include "avatar/imaging/image_contacts.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"
#include "avatar/imaging/volume_io.h"
#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>

namespace avatar::cli {

namespace {

namespace fs = std::filesystem;

ImagingOptions imagingOptions(const Args& args) {
  ImagingOptions o;
  o.denoiseSigma_vox = args.number("denoise", "voxels (Gaussian sigma)", false, o.denoiseSigma_vox);
  o.edgeBlur_vox = args.number("edge-blur", "voxels (0 = estimate)", false, 0.0);
  o.avatar.material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  const std::string evolution = args.has("evolution") ? args.text("evolution") : "edge";
  if (evolution == "edge")
    o.surface.evolution = GrainEvolution::GeodesicActiveContour;
  else if (evolution == "region")
    o.surface.evolution = GrainEvolution::RegionBased;
  else
    throw UsageError("--evolution " + evolution +
                     ": give region (Chan-Vese with known means) or edge (geodesic active contour)");
  // One grain intensity for the whole image (the Otsu bright mode) instead of each grain's own.
  if (args.has("image-grain-intensity")) o.ownGrainIntensity = false;
  o.progress = &std::cerr;
  return o;
}

Volume readScan(const Args& args, const std::string& path) {
  const double voxel =
      args.has("voxel-size") ? args.number("voxel-size", "metres per voxel", true) : 0.0;
  return readVolume(path, voxel);
}

std::vector<std::string> grainIds(const std::vector<ImagedGrain>& grains) {
  std::vector<std::string> ids;
  for (const ImagedGrain& g : grains) ids.push_back("grain_" + std::to_string(g.label));
  return ids;
}

std::vector<PlacedGrain> placed(const std::vector<ImagedGrain>& grains) {
  std::vector<PlacedGrain> out;
  for (const ImagedGrain& g : grains) out.push_back(g.grain);
  return out;
}

std::vector<int32_t> labelsOf(const std::vector<ImagedGrain>& grains) {
  std::vector<int32_t> out;
  for (const ImagedGrain& g : grains) out.push_back(g.label);
  return out;
}

// Everything one station's segmentation yields: the specimen, the grain table, the contacts.
void writeStation(const std::string& dir, const std::string& suffix, const ImagingResult& r,
                  double voxel_m) {
  writeGrainTable(dir + "/grains" + suffix + ".csv", r.grains, voxel_m);
  writeImageContacts(dir + "/contacts" + suffix + ".csv", imagedContacts(r), labelsOf(r.grains));
}

}  // namespace

int runImage(int argc, char** argv) {
  const Args args(argc, argv, 2, {"image-grain-intensity"});
  if (args.positional().size() != 1)
    throw UsageError("give one scan: a .tif/.tiff file, a folder of slices or a .hdr");
  const std::string out = args.text("o");
  Volume volume = readScan(args, args.positional()[0]);
  const Eigen::Vector3i dims = volume.dims;
  const double voxel_m = volume.voxelSize_m;
  const auto start = std::chrono::steady_clock::now();
  const ImagingResult r = scanToAvatars(std::move(volume), imagingOptions(args));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Only now that everything is in memory does the output folder appear.
  const std::vector<PlacedGrain> grains = placed(r.grains);
  writeSpecimen(out, grains, grainIds(r.grains));
  writeStation(out, "", r, voxel_m);
  writeSceneVdb(out + "/scene.vdb", grains, voxel_m);
  std::printf("IMAGE voxels=%dx%dx%d grains=%zu otsu=%.6g edge_blur_vox=%.3f wall_s=%.2f\n",
              dims.x(), dims.y(), dims.z(), r.grains.size(), r.otsu.threshold,
              r.phases.edgeBlur_vox, seconds);
  return 0;
}

int runScan(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  if (args.positional().size() != 1)
    throw UsageError("give one specimen: a folder with final_state.txt and avatars/");
  const std::string out = args.text("o");
  AvatarOptions morphology;
  const bool voxelGiven = args.has("avatar-voxel-size");
  if (voxelGiven)
    morphology.material.voxelSize_m =
        args.number("avatar-voxel-size", "metres per avatar voxel", true);
  const std::vector<PlacedGrain> grains = readSpecimen(
      args.positional()[0], {voxelGiven ? &morphology : nullptr, "--avatar-voxel-size M"});
  const ScanGeometry geometry =
      scanGeometryAround(grains, args.number("voxel-size", "metres per scan voxel", true),
                         args.number("margin", "voxels", true, 4.0));
  ScanOptions so;
  so.psfSigma_vox = args.number("psf", "voxels (Gaussian sigma)", false, 0.7);
  so.noiseFraction = args.number("noise", "fraction of the grain-void contrast", false, 0.02);
  so.seed = uint32_t(args.number("seed", "integer", false, 1.0));
  so.type = sampleTypeFromName(args.text("type", "uint16"));
  if (so.type == SampleType::UInt8)
    so.voidIntensity = 40.f, so.grainIntensity = 200.f;
  else if (so.type == SampleType::UInt16)
    so.voidIntensity = 10000.f, so.grainIntensity = 40000.f;
  std::cerr << "scan: " << grains.size() << " grains into " << geometry.dims.transpose()
            << " voxels\n";
  const Volume volume = renderScan(scanObjects(grains, geometry), geometry, so);
  if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path());
  writeVolume(out, volume);
  std::printf("SCAN grains=%zu voxels=%dx%dx%d voxel_m=%.6g origin_m=%.9g,%.9g,%.9g\n",
              grains.size(), geometry.dims.x(), geometry.dims.y(), geometry.dims.z(),
              geometry.voxelSize_m, geometry.origin_m.x(), geometry.origin_m.y(),
              geometry.origin_m.z());
  return 0;
}

namespace {

/// Points within two voxels of another grain (image voxel coordinates): not one grain's edge
/// there, so not used to track grain `own`.
std::function<bool(const Eigen::Vector3d&)> awayFromOthers(const LabelField& labels, int32_t own) {
  return [&labels, own](const Eigen::Vector3d& x) {
    const Eigen::Vector3i c = x.array().round().cast<int>();
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) {
          const Eigen::Vector3i q = (c + Eigen::Vector3i(di, dj, dk))
                                        .cwiseMax(0)
                                        .cwiseMin(labels.dims - Eigen::Vector3i::Ones());
          const int32_t l = labels.labels[labels.linear(q.x(), q.y(), q.z())];
          if (l != 0 && l != own) return false;
        }
    return true;
  };
}

}  // namespace

int runTrack(int argc, char** argv) {
  const Args args(argc, argv, 2, {"image-grain-intensity"});
  if (args.positional().size() != 2) throw UsageError("give two scans: STATION_A STATION_B");
  const std::string out = args.text("o");
  // One scan at a time in memory, each denoised in place; both denoised images are kept, since
  // small grains are tracked both ways (grain_tracking.h).
  ImagingOptions options = imagingOptions(args);
  options.keepFilteredImage = true;
  const ImagingResult ra = scanToAvatars(readScan(args, args.positional()[0]), options);
  const ImagingResult rb = scanToAvatars(readScan(args, args.positional()[1]), options);
  const double voxel_m = rb.filtered.voxelSize_m;
  if (std::abs(ra.grains.front().grain.avatar->voxelSize_m() - voxel_m) > 1e-12 * voxel_m)
    throw UsageError("the two stations have different voxel sizes");
  std::vector<double> diameters;
  for (const ImagedGrain& g : ra.grains)
    diameters.push_back(g.grain.avatar->equivalentDiameter_vox());
  std::nth_element(diameters.begin(), diameters.begin() + std::ptrdiff_t(diameters.size() / 2),
                   diameters.end());
  const double maxMove_m =
      args.number("max-displacement", "m", true, 0.5 * diameters[diameters.size() / 2] * voxel_m);
  const std::vector<PlacedGrain> grainsA = placed(ra.grains), grainsB = placed(rb.grains);
  const std::vector<int> match = matchGrains(grainsA, grainsB, maxMove_m);
  std::vector<GrainMotion> motion(ra.grains.size());
  const auto start = std::chrono::steady_clock::now();
  std::size_t tracked = 0;
  for (std::size_t g = 0; g < ra.grains.size(); ++g) {
    if (match[g] < 0) continue;
    const ImagedGrain& b = rb.grains[std::size_t(match[g])];
    motion[g] = trackGrainBetweenImages(ra.grains[g].grain, ImageLevelSet{&ra.filtered, grainPhases(ra, ra.grains[g])},
                                        b.grain, ImageLevelSet{&rb.filtered, grainPhases(rb, b)},
                                        awayFromOthers(ra.labels, ra.grains[g].label),
                                        awayFromOthers(rb.labels, b.label));
    ++tracked;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  fs::create_directories(out);
  writeTextAtomically(out + "/kinematics.csv", 9, [&](std::ostream& o) {
    // The tracking table `avatar analyze --tracking` reads (id, translation, rotation vector,
    // converged), with the new station's id, voxels, angle and fit quality beside it.
    o << "id,id_b,tx_vox,ty_vox,tz_vox,tx_m,ty_m,tz_m,rotx_rad,roty_rad,rotz_rad,angle_deg,"
         "residual_vox,points,converged\n";
    for (std::size_t g = 0; g < ra.grains.size(); ++g) {
      if (match[g] < 0) continue;
      const GrainMotion& m = motion[g];
      const Eigen::Vector3d t = m.translation_m / voxel_m;
      o << ra.grains[g].label << "," << rb.grains[std::size_t(match[g])].label << "," << t.x()
        << "," << t.y() << "," << t.z() << "," << m.translation_m.x() << "," << m.translation_m.y()
        << "," << m.translation_m.z() << "," << m.rotation.angle() * m.rotation.axis().x() << ","
        << m.rotation.angle() * m.rotation.axis().y() << ","
        << m.rotation.angle() * m.rotation.axis().z() << "," << m.rotation.angle() * 180.0 / M_PI
        << "," << m.residual_vox << "," << m.points << "," << (m.converged ? 1 : 0) << "\n";
    }
  });
  writeStation(out, "_a", ra, voxel_m);
  writeStation(out, "_b", rb, voxel_m);
  std::printf("TRACK grains_a=%zu grains_b=%zu tracked=%zu ms_per_grain=%.2f\n", ra.grains.size(),
              rb.grains.size(), tracked, tracked ? ms / double(tracked) : 0.0);
  return 0;
}

}  // namespace avatar::cli
