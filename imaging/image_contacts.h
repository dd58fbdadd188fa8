// Contacts from images: where and along which normal two segmented grains touch, from their two
// level sets alone (Vlahinic et al. 2017, eq. 2.3). With the proximity f = max(phi1, phi2) and
// weights w = exp(-(f - min f)) on a lattice around the pair,
//   x_contact = sum w x / sum w,   n_contact = n* / |n*|,  n* = sum w (grad phi1 - grad phi2).
#pragma once

#include "avatar/dem/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace avatar {

/// The sums run over the lattice points where f is within weightCutoff of its minimum: where both
/// grains' surfaces are within about a voxel of their closest approach. Measured over 5 trials
/// each (D = 20, 30, 40, noise 2.5 %), a cutoff of 1 against 6 (w > 0.25 %): convex-convex
/// 0.29 / 0.16 / 0.11 against 0.36 / 0.17 / 0.12 degree, convex-flat 0.31 / 0.24 / 0.19 against
/// 0.35 / 0.38 / 0.28, convex-concave 2.3 / 0.48 / 0.27 against 2.4 / 0.67 / 0.39: farther out
/// the sums take in the surfaces' segmentation errors, not the contact.
struct ImageContactOptions {
  double latticeSpacing_vox = 0.5;  ///< lattice of the sums, in the first grain's voxels
  double touching_vox = 1.0;        ///< a pair touches when min f is below this
  /// Points with f - min f above it are left out (w < 61 %). Measured on 20 synthetic trials
  /// each at 5 % noise: 1.0 (w < 37 %) gave convex-flat 0.37 degree at D = 20 and
  /// convex-concave 0.70 at D = 30; 0.5 gives 0.25 and 0.60 (convex-convex 0.28 -> 0.29, within
  /// the trials' scatter): beyond half a voxel the samples mostly weigh the two level sets'
  /// segmentation errors over a wide cap, not the contact.
  double weightCutoff = 0.5;
};

struct ImageContact {
  std::size_t first = 0, second = 0;  ///< indices of the grains
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, from the first grain to the second
  double minProximity_vox = 0.0;                      ///< min f: < 0 where the level sets overlap
};

/// The contact of two placed grains, or nothing when they do not touch.
std::optional<ImageContact> imageContact(const PlacedGrain& first, const PlacedGrain& second,
                                         const ImageContactOptions& options = {});

/// Every touching pair (bounding spheres overlapping, then min f below the threshold), TBB-
/// parallel over grains, sorted by (first, second).
std::vector<ImageContact> imageContacts(const std::vector<PlacedGrain>& grains,
                                        const ImageContactOptions& options = {});

struct ImagingResult;

/// The contacts of a segmented scan (scanToAvatars), indexed into result.grains: every pair
/// whose neck fit succeeded (ContactSplit::neckFitted) takes its point and normal from the
/// closest approach of the two fitted surfaces (neck_fit.h), every other touching pair from its
/// level sets (imageContact). Why: in a neck the blur leaves unresolved, both avatars end on
/// the same split surface, f is flat over the whole neck and the weighted centroid strays with
/// every hundredth of a voxel of difference between the two avatars' copies of it; the normal
/// then tilts by the split's curvature (a ball in a cup of twice its radius at D = 20: 4-6
/// degrees per voxel of stray, 0.43 degree mean noise-free over 20 trials, against 0.034 from
/// the neck fit).
std::vector<ImageContact> imagedContacts(const ImagingResult& result,
                                         const ImageContactOptions& options = {});

/// CSV: first,second (the given ids), centroid x y z (m), normal x y z, min_proximity_vox. Atomic.
void writeImageContacts(const std::string& path, const std::vector<ImageContact>& contacts,
                        const std::vector<int32_t>& ids);

}  // namespace avatar
