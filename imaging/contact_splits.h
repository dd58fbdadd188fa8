// Where two touching grains divide the bright neck between them. In the image the gap near a
// contact is filled by the blur, and the watershed boundary through it is a voxel staircase
// that tilts contact normals by degrees. Instead each grain's surface is fitted (sphere or
// plane) on a ring just outside the neck, where the gap is open, and the neck is split along
// the medial surface of the two fitted surfaces, f_first = f_second: for two spheres the
// hyperboloid through the contact point at right angles to the centre line, for a sphere on a
// plate the paraboloid tangent to the plate, for a sphere in a cup the surface tangent to both.
#pragma once

#include "avatar/imaging/grain_level_set.h"
#include "avatar/imaging/volume.h"

#include <Eigen/Core>

#include <vector>

namespace avatar {

/// A fitted local surface: signed distance, negative inside the grain (sphere or plane).
struct LocalSurface {
  bool sphere = true;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< sphere centre, or a point of the plane
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< plane normal (outwards)
  double radius = 0.0;
  double orientation = 1.0;  ///< -1 where the grain lies outside the sphere (a cup)
  double distance(const Eigen::Vector3d& x) const {
    return sphere ? orientation * ((x - point).norm() - radius) : normal.dot(x - point);
  }
};

struct ContactSplit {
  int32_t first = 0, second = 0;  ///< labels, first < second
  Eigen::Vector3d neckCentre_vox = Eigen::Vector3d::Zero();
  double neckRadius_vox = 0.0;  ///< of the watershed interface (equal-area disc)
  LocalSurface firstSurface, secondSurface;
  /// The two surfaces refined on the image's intensity in the neck (neck_fit.h), where that fit
  /// succeeded; the contact's point and normal come from them (imagedContacts). The split below
  /// stays the ring fits' (the avatars' necks were measured with it).
  bool neckFitted = false;
  LocalSurface neckFirst, neckSecond;
  /// Signed distance to the split, positive on `other`'s side, for a grain of the pair.
  double splitDistance(int32_t own, const Eigen::Vector3d& x) const {
    const LocalSurface& mine = own == first ? firstSurface : secondSurface;
    const LocalSurface& theirs = own == first ? secondSurface : firstSurface;
    return 0.5 * (mine.distance(x) - theirs.distance(x));
  }
};

/// One split per pair of labels sharing watershed faces whose two fits succeeded (at least 12
/// edge points each: on the ring, facing the other grain, where at least half a point per
/// voxel^2 of the ring does; else anywhere on the grain's free surface within 12 voxels of the
/// neck), from the denoised image and its phases.
/// TBB-parallel over pairs. A cup's ring mixes the dimple with its rim and outer surface: its
/// sphere is the better of a trimmed least-squares fit and a consensus (RANSAC) fit.
/// grainMeans (optional, index label - 1): each grain's own intensity (grain_intensity.h), whose
/// mid grey places its edge points; the image's phases.grainMean where absent.
/// With phases.edgeBlur_vox > 0 each pair's surfaces are also refined on the neck's intensity
/// (neck_fit.h).
std::vector<ContactSplit> contactSplits(const Volume& image, const LabelField& labels,
                                        const PhaseModel& phases,
                                        const std::vector<float>* grainMeans = nullptr);

}  // namespace avatar
