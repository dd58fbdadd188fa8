#include "avatar/dem/analysis/best_fit_strain.h"

#include <Eigen/Dense>

namespace avatar {

BestFitStrain bestFitStrain(const std::vector<Eigen::Vector3d>& positions_m,
                            const std::vector<Eigen::Vector3d>& displacements_m,
                            const std::vector<int>& indices) {
  BestFitStrain out;
  if (indices.size() < 4) return out;
  Eigen::Vector3d meanX = Eigen::Vector3d::Zero(), meanU = Eigen::Vector3d::Zero();
  for (int i : indices) {
    meanX += positions_m[i];
    meanU += displacements_m[i];
  }
  meanX /= static_cast<double>(indices.size());
  meanU /= static_cast<double>(indices.size());
  Eigen::Matrix3d xx = Eigen::Matrix3d::Zero(), ux = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d dx = positions_m[i] - meanX, du = displacements_m[i] - meanU;
    xx += dx * dx.transpose();
    ux += du * dx.transpose();
  }
  // alpha X = U with X symmetric: alpha = U X^-1. A nearly flat point set (hull slivers) makes X
  // singular; reject it by its conditioning rather than return a huge spurious strain.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(xx);
  if (!(eig.eigenvalues()(0) > 1e-6 * eig.eigenvalues()(2))) return out;
  out.gradient = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                 eig.eigenvectors().transpose();
  out.gradient = ux * out.gradient;
  out.strain = 0.5 * (out.gradient + out.gradient.transpose());
  out.valid = true;
  return out;
}

double deviatoricStrainInvariant(const Eigen::Matrix3d& strain) {
  const Eigen::Matrix3d dev = strain - strain.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return std::sqrt(2.0 / 3.0) * dev.norm();
}

}  // namespace avatar
