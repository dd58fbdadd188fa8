#include "avatar/vdb/mass_properties.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace avatar {

double insideFraction(double phi_vox, double eps_vox) {
  if (phi_vox >= eps_vox) return 0.0;
  if (phi_vox <= -eps_vox) return 1.0;
  const double s = -phi_vox / eps_vox;
  return 0.5 * (1.0 + s + std::sin(M_PI * s) / M_PI);
}

double smoothedDelta(double phi_vox, double eps_vox) {
  if (std::abs(phi_vox) >= eps_vox) return 0.0;
  return (1.0 + std::cos(M_PI * phi_vox / eps_vox)) / (2.0 * eps_vox);
}

MassProperties computeMassProperties(const DenseSdf& sdf, const HeavisideOptions& options) {
  const double eps = options.halfWidth_vox;
  const double k = eps * eps * (1.0 / 6.0 - 1.0 / (M_PI * M_PI));
  // Accumulate in a fixed order (x fastest): the result does not depend on threading.
  double m0 = 0.0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
  auto value = [&](int i, int j, int k3) {
    // Outside the box the grain is absent: the box edge is at least one voxel outside.
    return sdf.contains(i, j, k3) ? double(sdf.at(i, j, k3)) : eps;
  };
  for (int kk = 0; kk < sdf.dims.z(); ++kk)
    for (int j = 0; j < sdf.dims.y(); ++j)
      for (int i = 0; i < sdf.dims.x(); ++i) {
        const int gi = sdf.lo.x() + i, gj = sdf.lo.y() + j, gk = sdf.lo.z() + kk;
        const double phi = sdf.at(gi, gj, gk);
        const double h = insideFraction(phi, eps);
        if (h == 0.0 && phi >= eps) continue;
        const Eigen::Vector3d x(gi, gj, gk);
        m0 += h;
        m1 += h * x;
        m2 += h * (x * x.transpose());
        if (!options.curvatureCorrection || std::abs(phi) >= eps) continue;
        // A distance changes by at most one voxel between neighbours: this bounds clamped values
        // beyond the stored band.
        auto near = [&](int a, int b, int c) { return std::clamp(value(a, b, c), phi - 1.0, phi + 1.0); };
        const double xp = near(gi + 1, gj, gk), xm = near(gi - 1, gj, gk);
        const double yp = near(gi, gj + 1, gk), ym = near(gi, gj - 1, gk);
        const double zp = near(gi, gj, gk + 1), zm = near(gi, gj, gk - 1);
        const double lap = xp + xm + yp + ym + zp + zm - 6.0 * phi;
        const Eigen::Vector3d g(0.5 * (xp - xm), 0.5 * (yp - ym), 0.5 * (zp - zm));
        // The correction assumes a smooth distance field (|grad phi| = 1). At a sharp edge or a
        // ridge of phi the central-difference gradient shrinks (0.71 across a right-angle kink):
        // there the Laplacian is no surface curvature, so leave the plain Heaviside alone.
        if (g.squaredNorm() < 0.95 * 0.95) continue;
        // Likewise where the level sets bend on the voxel scale (radius below 4 voxels, e.g. just
        // outside a sharp edge): the leading-order bias formula no longer holds there.
        if (std::abs(lap) > 0.5) continue;
        const double w = k * smoothedDelta(phi, eps);
        m0 -= w * lap;
        m1 -= w * (lap * x + g);
        m2 -= w * (lap * (x * x.transpose()) + x * g.transpose() + g * x.transpose());
      }
  MassProperties mp;
  mp.volume_vox3 = m0;
  if (m0 <= 0.0) return mp;
  mp.centroid_vox = m1 / m0;
  const Eigen::Matrix3d second = m2 - m0 * mp.centroid_vox * mp.centroid_vox.transpose();
  mp.inertia_vox5 = second.trace() * Eigen::Matrix3d::Identity() - second;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia_vox5);
  mp.principalMoments_vox5 = eig.eigenvalues();
  mp.principalAxes = eig.eigenvectors();
  if (mp.principalAxes.determinant() < 0) mp.principalAxes.col(2) *= -1.0;
  return mp;
}

}  // namespace avatar
