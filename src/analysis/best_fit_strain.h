// Cundall's best-fit strain (Bagi 2006; the thesis's eq. 4.1-4.2): the displacement gradient
// alpha that best maps position deviations onto displacement deviations of a set of points,
//   (sum_p x~_n x~_m) alpha_ni = sum_p du~_i x~_m,
// with x~ and du~ the deviations from the set's mean position and mean displacement. The strain
// is the symmetric part of alpha (small-strain, extension positive); an affine displacement
// field u = A x + b is recovered exactly.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace avatar {

struct BestFitStrain {
  Eigen::Matrix3d gradient =
      Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());  ///< du_i/dx_j
  Eigen::Matrix3d strain =
      Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());  ///< sym(gradient)
  bool valid = false;  ///< false when the points do not span 3-D (NaN entries then)
};

/// Best fit over the points `indices` of `positions_m` (reference) with `displacements_m`.
BestFitStrain bestFitStrain(const std::vector<Eigen::Vector3d>& positions_m,
                            const std::vector<Eigen::Vector3d>& displacements_m,
                            const std::vector<int>& indices);

/// eps_s = sqrt(2/3) |eps - tr(eps)/3 I| (Frobenius norm; Borja and Andrade 2006).
double deviatoricStrainInvariant(const Eigen::Matrix3d& strain);

}  // namespace avatar
