// The LS-imaging pipeline: a greyscale XRCT volume to one avatar per grain.
//   1. denoise (Gaussian; see ImagingOptions::denoiseSigma_vox); the edge map (|grad I|) of the
//      edge-based evolution is made per grain box in step 3;
//   2. Otsu threshold (phases), distance transform and marker-controlled watershed (grains);
//   3. per grain, its own intensity (grain_intensity.h) and the level-set evolution of
//      grain_level_set.h on the greyscale image;
//   4. the zero level set meshed (OpenVDB volumeToMesh) and made an avatar in its principal
//      frame, placed where it lies; shape statistics of the mesh for the grain table.
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/imaging/contact_splits.h"
#include "avatar/imaging/grain_level_set.h"
#include "avatar/imaging/otsu_threshold.h"
#include "avatar/imaging/watershed.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/shape/shape_statistics.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace avatar {

struct ImagingOptions {
  /// Gaussian denoising, voxels. Non-local means would cost ~10^4 operations per voxel (too slow
  /// for a 512^3 scan in minutes on 2 cores); a Gaussian leaves a plane's mid-grey surface in
  /// place and its bias on curved surfaces (sigma^2 kappa / 2) is removed in step 3.
  double denoiseSigma_vox = 0.7;
  /// Blur of the grain edges (PSF, partial volume and denoising together), voxels; 0 = estimate it
  /// from the image (estimateEdgeBlur_vox).
  double edgeBlur_vox = 0.0;
  WatershedOptions watershed;
  GrainSurfaceOptions surface;
  /// Each grain's edge at its own mid grey, from its own interior's intensity (grain_intensity.h:
  /// mixed minerals), instead of the image's grain phase (the Otsu bright mode) for all; the
  /// edge blur (when estimated) is then measured again with each grain's own contrast.
  bool ownGrainIntensity = true;
  /// Material and node spacing of the avatars; the voxel size is the volume's.
  AvatarOptions avatar;
  std::ostream* progress = nullptr;  ///< a line per 10 % of the grains
  bool keepFilteredImage =
      false;  ///< return the denoised image (tracking into this station needs it)
};

struct ImagedGrain {
  int32_t label = 0;
  /// Position in metres from the centre of voxel (0, 0, 0); orientation: avatar frame -> image
  /// axes.
  PlacedGrain grain;
  ShapeStatistics shape;  ///< voxel units
  float intensity = 0.f;  ///< its grain-phase intensity in the denoised image (a mineral's brightness)
};

struct ImagingResult {
  double voxelSize_m = 0.0;         ///< the scan's
  std::vector<ImagedGrain> grains;  ///< by label
  TwoPhaseThreshold otsu;
  PhaseModel phases;
  LabelField labels;  ///< the watershed labels, image voxels
  /// How each pair of touching labels divides its neck, with the surfaces fitted there (image
  /// voxels): where imagedContacts (image_contacts.h) takes the contacts' normals from.
  std::vector<ContactSplit> splits;
  Volume filtered;    ///< the denoised image, when ImagingOptions::keepFilteredImage
};

/// The phases of one grain of a segmentation: the image's, with the grain's own intensity.
inline PhaseModel grainPhases(const ImagingResult& r, const ImagedGrain& g) {
  return r.phases.withGrainMean(g.intensity);
}

/// Throws std::invalid_argument for a volume without a voxel size, a constant image, or one in
/// which no grain is found (the message says which).
ImagingResult scanToAvatars(const Volume& volume, const ImagingOptions& options = {});
/// The same, denoising the given volume in place (a Hostun-size scan is 3.4 GB as float).
ImagingResult scanToAvatars(Volume&& volume, const ImagingOptions& options = {});

/// The grain table: id, centroid (m), orientation quaternion, volume (m^3), equivalent
/// diameter (m), principal axis lengths L I S (m), sphericity, convexity, intensity (the
/// denoised image's units). Written atomically.
void writeGrainTable(const std::string& path, const std::vector<ImagedGrain>& grains,
                     double voxelSize_m);

}  // namespace avatar
