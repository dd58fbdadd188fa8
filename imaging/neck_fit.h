// The two surfaces of a contact fitted to the image's intensity around the neck. Near a contact
// the blur fills the gap: thresholds and each grain's own edge see one bright neck, and the
// proximity of the two level sets there is flat (image_contacts.h). The intensity still holds
// the gap: blurring is linear, so the image of two grains is the sum of their blurred
// indicators, I(x) = v + C_a Phi(-d_a(x) / s) + C_b Phi(-d_b(x) / s) with d the signed
// distance to each grain's local surface (sphere or plane), v the void level, C each grain's
// contrast and s the edge blur (Phi: the normal CDF; a blurred half-space). Fitted by robust
// least squares over the voxels near either surface within the neck, it places both surfaces
// where the gap is unresolved, and the contact is their closest approach.
#pragma once

#include "avatar/imaging/contact_splits.h"
#include "avatar/imaging/volume.h"

#include <Eigen/Core>

#include <optional>

namespace avatar {

struct NeckFitOptions {
  /// Voxels within the watershed interface's radius plus this of its centre. Measured on 20
  /// noise-free convex-concave trials (D = 20): 2 gave 0.034 degree, 4 gave 0.044 (farther out
  /// a cup's rim breaks its sphere).
  double pad_vox = 2.0;
  /// At most this many voxels (every k-th of those near a surface, in scan order): the cost.
  std::size_t maxVoxels = 6000;
  int rounds = 4;  ///< of iteratively reweighted least squares (Cauchy weights)
};

struct NeckFit {
  LocalSurface first, second;  ///< the split's labels' surfaces, refined (radii: the true surface)
  double blur_vox = 0.0;       ///< the fitted edge blur
  double rms = 0.0;            ///< residual RMS, as a fraction of the first grain's contrast
  std::size_t voxels = 0;
};

/// Refines the split's two ring-fitted surfaces on the image. Nothing where the model does not
/// hold: fewer than 50 voxels, a fitted blur more than 20 % off blur_vox, or a surface moved by
/// a voxel or more, or tilted by 20 degrees or more, at the neck's centre from its ring fit.
/// firstMean, secondMean: each grain's own intensity; voidMean and blur_vox: the phases'.
std::optional<NeckFit> fitNeck(const Volume& image, const LabelField& labels,
                               const ContactSplit& split, float firstMean, float secondMean,
                               float voidMean, double blur_vox, const NeckFitOptions& options = {});

/// The closest approach of two local surfaces (first's outward normal there, pointing to the
/// second; the point midway between them) and the gap (negative where they overlap), voxels.
/// Nothing for two concave spheres or a cup against a plane (no closest approach).
struct SurfaceContact {
  Eigen::Vector3d point_vox = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double gap_vox = 0.0;
};
std::optional<SurfaceContact> closestApproach(const LocalSurface& first, const LocalSurface& second,
                                              const Eigen::Vector3d& near_vox);

}  // namespace avatar
