#include "avatar/dem/rigid_body_motion.h"

#include <cmath>

namespace avatar {
namespace {

Eigen::Vector3d nonViscous(const Eigen::Vector3d& f, const Eigen::Vector3d& v, double alpha) {
  Eigen::Vector3d out = f;
  for (int a = 0; a < 3; ++a) {
    const double s = v[a] > 0.0 ? 1.0 : (v[a] < 0.0 ? -1.0 : 0.0);
    out[a] -= alpha * std::abs(f[a]) * s;
  }
  return out;
}

}  // namespace

Eigen::Quaterniond rotationIncrement(const Eigen::Vector3d& w, double dt_s) {
  const double angle = w.norm() * dt_s;
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / w.norm()));
}

void integrateBody(Body& b, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                   const Eigen::Vector3d& flow, const Damping& damping, double dt) {
  if (b.fixed) {
    b.position_m += (b.velocity_m_s + flow) * dt;
    b.orientation =
        (b.orientation * rotationIncrement(b.angularVelocityBody_rad_s, dt)).normalized();
    return;
  }
  const Eigen::Vector3d& I = b.inertia_kgm2;
  Eigen::Vector3d f = force;
  Eigen::Vector3d t = b.orientation.conjugate() * torque;  // principal frame
  Eigen::Vector3d& w0 = b.angularVelocityBody_rad_s;
  switch (damping.kind) {
    case Damping::Kind::NonViscous:
      f = nonViscous(f, b.velocity_m_s, damping.coefficient);
      t = nonViscous(t, w0, damping.coefficient);
      break;
    case Damping::Kind::Viscous:
      f -= damping.coefficient * b.mass_kg * b.velocity_m_s;
      t -= damping.coefficient * I.cwiseProduct(w0);
      break;
    case Damping::Kind::None:
      break;
  }
  b.velocity_m_s += dt * f / b.mass_kg;
  b.position_m += dt * (b.velocity_m_s + flow);

  // Euler: I dw/dt = t - w x (I w). Predict w at the full step, then correct twice with the
  // gyroscopic term evaluated there (Walton and Braun's predictor-corrector).
  auto rate = [&](const Eigen::Vector3d& w) {
    return Eigen::Vector3d((t - w.cross(I.cwiseProduct(w))).cwiseQuotient(I));
  };
  Eigen::Vector3d wMid = w0 + 0.5 * dt * rate(w0);
  Eigen::Vector3d w1 = w0;
  for (int k = 0; k < 3; ++k) {
    w1 = w0 + dt * rate(wMid);
    wMid = 0.5 * (w0 + w1);
  }
  w0 = w1;
  b.orientation = (b.orientation * rotationIncrement(w1, dt)).normalized();
}

}  // namespace avatar
