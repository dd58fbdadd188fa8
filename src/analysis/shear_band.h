// The shear band as the thesis measures it (section 4.5): the grains whose incremental rotation
// or incremental local deviatoric strain exceeds the mean by two standard deviations, the
// best-fit plane through them, its inclination theta (from the plane normal to loading) and its
// orientation phi (in that plane), and the profiles of strain and rotation across it, whose
// width gives the band's thickness.
#pragma once

#include "avatar/dem/analysis/grain_increments.h"

#include <Eigen/Core>

#include <vector>

namespace avatar {

struct BandPlane {
  bool found = false;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< centroid of the grains it was fitted to
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, pointing along the loading axis
  double inclination_deg = 0.0;  ///< theta: angle between the band and the plane normal to loading
  double orientation_deg =
      0.0;                     ///< phi: azimuth of the normal's projection on that plane, [0, 360)
  std::size_t grains = 0;      ///< flagged grains kept by the fit
  double rmsDistance_m = 0.0;  ///< of those grains from the plane
};

/// Which grains are above mean + `sigmas` standard deviations of `value`, among `usable` ones.
std::vector<bool> flagOutliers(const std::vector<double>& value, const std::vector<bool>& usable,
                               double sigmas);

/// Total-least-squares plane through the flagged positions (Eigen's symmetric eigensolver).
/// Flagged grains far from the plane (beyond 3 robust standard deviations) are dropped and the
/// plane refitted a few times, so scattered outliers away from the band do not tilt it.
BandPlane fitBandPlane(const std::vector<Eigen::Vector3d>& positions_m,
                       const std::vector<bool>& flagged, const Eigen::Vector3d& loadingAxis);

/// Theta and phi of a plane with unit `normal` (thesis fig. 4.12); phi is measured from the
/// loading frame's first lateral axis (x for loading along z).
void bandAngles(const Eigen::Vector3d& normal, const Eigen::Vector3d& loadingAxis,
                double& inclination_deg, double& orientation_deg);

struct BandProfile {
  std::vector<double> distance_m;  ///< bin centres, signed distance from the plane
  std::vector<double> meanStrain;  ///< mean eps_s of the grains in the bin (NaN when empty)
  std::vector<double> meanRotation_rad;
  std::vector<std::size_t> grains;
};

/// Grains binned by signed distance from `band` (bin width in metres).
BandProfile bandProfile(const std::vector<GrainIncrement>& grains, const BandPlane& band,
                        double binWidth_m);

/// Full width at half maximum of a profile above its baseline (the median of the bins), with
/// linear interpolation of the crossings; 0 when the profile has no peak.
double profileWidth_m(const std::vector<double>& distance_m, const std::vector<double>& value);

}  // namespace avatar
