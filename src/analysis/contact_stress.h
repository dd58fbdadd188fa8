// Average stress from contact forces (Christoffersen, Mehrabadi and Nemat-Nasser 1981; the
// thesis's eq. 4.5), sigma = (1/V) sum_c F_c (x) d_c, compression positive, with F the force on
// grain a and d the branch vector towards a's centroid (from b's centroid, or from the contact
// point for a wall: the wall terms close the identity with the boundary tractions). Its
// principal stresses, the inclination of sigma1, and the Mohr-Coulomb and Roscoe predictions of
// the shear band's inclination from the mobilised friction and dilatancy angles.
#pragma once

#include "avatar/dem/analysis/station.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace avatar {

/// Sum over the contacts `select` accepts (all when empty), divided by `volume_m3`.
Eigen::Matrix3d christoffersenStress_Pa(
    const std::vector<StationContact>& contacts, double volume_m3,
    const std::function<bool(const StationContact&)>& select = {});

struct PrincipalStress {
  Eigen::Vector3d values_Pa = Eigen::Vector3d::Zero();       ///< sigma1 >= sigma2 >= sigma3
  Eigen::Matrix3d directions = Eigen::Matrix3d::Identity();  ///< columns, unit
  double sigma1Inclination_deg = 0.0;  ///< angle between sigma1 and the loading axis
  double mobilisedFriction_deg = 0.0;  ///< asin((s1 - s3) / (s1 + s3))
};

/// Of the symmetric part of `stress_Pa`.
PrincipalStress principalStress(const Eigen::Matrix3d& stress_Pa,
                                const Eigen::Vector3d& loadingAxis);

/// Dilatancy angle of a strain increment (extension positive, as best_fit_strain.h gives it)
/// from its major and minor principal values: sin psi = -(d1 + d3) / (d1 - d3) with compression
/// positive, the plane-strain form that suits the band's kinematics (psi > 0 for dilation).
double dilatancyAngle_deg(const Eigen::Matrix3d& strainIncrement);

/// theta_MC = 45 + phi_max / 2 (eq. 4.3) and theta_R = 45 + psi_max / 2 (eq. 4.4), degrees.
inline double mohrCoulombInclination_deg(double friction_deg) { return 45.0 + 0.5 * friction_deg; }
inline double roscoeInclination_deg(double dilatancy_deg) { return 45.0 + 0.5 * dilatancy_deg; }

}  // namespace avatar
