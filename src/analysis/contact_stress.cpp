#include "avatar/dem/analysis/contact_stress.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
namespace {
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
}

Eigen::Matrix3d christoffersenStress_Pa(const std::vector<StationContact>& contacts,
                                        double volume_m3,
                                        const std::function<bool(const StationContact&)>& select) {
  if (!(volume_m3 > 0.0))
    throw std::invalid_argument("contact stress: the volume must be positive (m^3)");
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const StationContact& c : contacts)
    if (!select || select(c)) s += c.force_N * c.branch_m.transpose();
  return s / volume_m3;
}

PrincipalStress principalStress(const Eigen::Matrix3d& stress_Pa,
                                const Eigen::Vector3d& loadingAxis) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 *
                                                           (stress_Pa + stress_Pa.transpose()));
  PrincipalStress p;
  for (int k = 0; k < 3; ++k) {  // eigenvalues ascend: reverse for sigma1 first
    p.values_Pa(k) = eig.eigenvalues()(2 - k);
    p.directions.col(k) = eig.eigenvectors().col(2 - k);
  }
  p.sigma1Inclination_deg =
      std::acos(std::min(1.0, std::abs(p.directions.col(0).dot(loadingAxis.normalized())))) *
      kDegPerRad;
  const double s1 = p.values_Pa(0), s3 = p.values_Pa(2);
  p.mobilisedFriction_deg = s1 + s3 > 0 ? std::asin((s1 - s3) / (s1 + s3)) * kDegPerRad : 0.0;
  return p;
}

double dilatancyAngle_deg(const Eigen::Matrix3d& strainIncrement) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
      -0.5 * (strainIncrement + strainIncrement.transpose()));  // compression positive
  const double d1 = eig.eigenvalues()(2), d3 = eig.eigenvalues()(0);
  if (!(d1 - d3 > 0)) return 0.0;
  return std::asin(std::clamp(-(d1 + d3) / (d1 - d3), -1.0, 1.0)) * kDegPerRad;
}

}  // namespace avatar
