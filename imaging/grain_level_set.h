// One grain's sub-voxel level set from the greyscale image: a level-set evolution from its
// watershed region to the grain edge, kept out of its neighbours' regions, then placed on the
// image's mid-grey iso-surface with the blur's curvature bias removed.
#pragma once

#include "avatar/imaging/volume.h"
#include "avatar/vdb/dense_sdf.h"

#include <Eigen/Core>

namespace avatar {

struct ContactSplit;

/// What the segmentation learnt about the image as a whole.
struct PhaseModel {
  float grainMean = 1.f;  ///< mean intensity of the grain phase
  float voidMean = 0.f;   ///< mean intensity of the void phase
  /// Standard deviation of the Gaussian the edges are blurred by (point-spread function, partial
  /// volume and denoising together), voxels: the mid-grey surface of a blurred grain lies
  /// sigma^2 kappa / 2 inside the true one (kappa: sum of principal curvatures).
  double edgeBlur_vox = 0.0;
  float threshold() const { return 0.5f * (grainMean + voidMean); }
  /// The same phases for one grain of its own intensity (grain_intensity.h: mixed minerals).
  PhaseModel withGrainMean(float ownGrainMean) const {
    PhaseModel p = *this;
    p.grainMean = ownGrainMean;
    return p;
  }
};

/// How the front moves from the watershed region to the grain edge.
enum class GrainEvolution {
  /// Region-based: Chan-Vese with the two phase means known (the speed is the intensity's side of
  /// the grain's mid grey).
  RegionBased,
  /// Edge-based: the geodesic active contour (Caselles et al. 1997, Kichenassamy et al. 1996) on
  /// the edge map g = 1 / (1 + (|grad I| / lambda)^2) of the denoised image.
  GeodesicActiveContour,
};

struct GrainSurfaceOptions {
  /// Edge-based by default: 500 irregular grains (imaging-segmentation), surface RMS 0.146 ->
  /// 0.132 voxel, and 0.173 -> 0.156 where grain brightness varies by 40 %.
  GrainEvolution evolution = GrainEvolution::GeodesicActiveContour;
  int margin_vox = 3;            ///< voxels around the watershed region's box
  int evolutionSteps = 12;       ///< explicit steps of the evolution
  double timeStep = 0.4;         ///< voxels per step at unit speed (CFL: <= 0.5)
  double curvatureWeight = 0.1;  ///< weight of the curvature term (smooths noise)
  bool correctBlurBias = true;   ///< remove the sigma^2 kappa / 2 shift of the mid-grey surface
};

/// The level set of grain `label` (negative inside, voxel units) on a dense box in image index
/// coordinates: the watershed region's box grown by the margin, clipped to the image.
///
/// phases: this grain's (its own grain intensity: grain_intensity.h). From the signed distance of
/// the watershed region, 12 explicit steps of either
///   edge-based (GrainEvolution::GeodesicActiveContour, the default):
///     phi_t = g w kappa |grad phi| + grad g . grad phi,  g = 1 / (1 + (|grad I| / lambda)^2),
///     lambda = contrast / 10: the front is carried onto the edge map's valley from either side
///     (upwind per axis; no balloon force: the region starts within a voxel or two of the edge);
///   region-based (GrainEvolution::RegionBased, Chan-Vese with the phase means known):
///     phi_t = -F |grad phi| + w kappa |grad phi|,  F = clamp((I - mid) / (contrast / 2), -1, 1),
///     upwind (Godunov);
/// and after every step phi = max(phi, s) with s the signed distance to the other grains' regions
/// (or their contact splits), so touching grains cannot leak into each other. Where the evolved
/// band reaches, phi is then the image's own distance to the edge: the inverted erf profile
/// (edge_profile.h), less the blur's sigma^2 kappa / 2 bias; (mid - I) / |grad I| where the blur
/// is unknown.
/// The grid is dense because a grain's box at D = 20-40 voxels is at most 64^3 floats, where a
/// narrow band gains nothing (see shared/research/openvdb-facts.md); the avatar that results is
/// sparse.
/// splits (optional): this grain's contacts (contact_splits.h), which place the split between
/// touching grains in their necks.
DenseSdf grainLevelSet(const Volume& image, const LabelField& labels, int32_t label,
                       const Eigen::Vector3i& regionLo, const Eigen::Vector3i& regionHi,
                       const PhaseModel& phases, const GrainSurfaceOptions& options = {},
                       const std::vector<const ContactSplit*>* splits = nullptr);

/// The blur of the grain edges from the image: the median central-difference gradient over
/// voxels within 10 % of the mid level, matched (bisection) to its value for a Gaussian-blurred
/// step of the same contrast, taken over edge orientations uniform on the sphere (component a
/// of an edge with normal n is C (Phi(n_a/sigma) - Phi(-n_a/sigma)) / 2). Voxels: the image's.
double estimateEdgeBlur_vox(const Volume& image, const PhaseModel& phases);
/// The same bisection from given steepness samples: |grad I| / contrast at near-mid voxels (each
/// voxel's own grain contrast where grains differ: grain_intensity.h); 0 for fewer than 16.
double edgeBlurFromSteepness_vox(std::vector<float> steepness);

}  // namespace avatar
