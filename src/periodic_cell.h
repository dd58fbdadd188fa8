// A periodic cell: an axis-aligned box whose opposite sides are identified, deforming with a
// homogeneous diagonal strain rate (prescribed per axis, or servo-controlled to a target stress)
// for element tests without walls. Bodies move with the cell's flow plus their own fluctuation.
//
// Only diagonal (extension/compression) strain rates: enough for isotropic, oedometric and
// triaxial paths; shearing cells (off-diagonal velocity gradient) are not implemented.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace avatar {

struct PeriodicCell {
  bool enabled = false;
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  Eigen::Vector3d strainRate_1_s = Eigen::Vector3d::Zero();  ///< d(size)/dt / size, per axis
  /// Axes whose strain rate a servo sets each step to reach targetStress_Pa (compression > 0).
  std::array<bool, 3> stressControlled = {false, false, false};
  Eigen::Vector3d targetStress_Pa = Eigen::Vector3d::Zero();
  double maxStrainRate_1_s = 0.1;  ///< servo: largest |strain rate|
  double servoGain = 1.0;  ///< servo: strain rate = gain * maxRate * (sigma - target) / |target|

  double volume_m3() const { return size_m.prod(); }
  /// Velocity of the homogeneous flow at a point (the origin is fixed).
  Eigen::Vector3d flowVelocity_m_s(const Eigen::Vector3d& p_m) const {
    return strainRate_1_s.cwiseProduct(p_m);
  }
  /// The point moved into [0, size) on every axis.
  Eigen::Vector3d wrap(const Eigen::Vector3d& p_m) const {
    Eigen::Vector3d q = p_m;
    for (int a = 0; a < 3; ++a) q[a] -= size_m[a] * std::floor(q[a] / size_m[a]);
    return q;
  }
  /// Sets the servo-controlled strain rates from the measured stress diagonal (Pa, compression >
  /// 0).
  void servo(const Eigen::Vector3d& stressDiagonal_Pa) {
    for (int a = 0; a < 3; ++a) {
      if (!stressControlled[a]) continue;
      const double scale = std::max(std::abs(targetStress_Pa[a]), 1e-12);
      const double rate =
          servoGain * maxStrainRate_1_s * (stressDiagonal_Pa[a] - targetStress_Pa[a]) / scale;
      strainRate_1_s[a] = std::max(-maxStrainRate_1_s, std::min(maxStrainRate_1_s, rate));
    }
  }
  /// Deforms the cell over dt_s.
  void advance(double dt_s) {
    size_m = size_m.cwiseProduct((strainRate_1_s * dt_s).array().exp().matrix());
  }
};

}  // namespace avatar
