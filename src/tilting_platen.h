// The loading platen of the 2018 study (thesis section 4.3): a rigid cylinder pushed by a ram
// that does not slip on it, so its only freedoms are the ram's prescribed vertical motion and a
// rotation about the ram tip. Its face is a plane wall of the simulation; each step the grains'
// force and moment on the face (and on the membrane row fixed to it) turn the platen about the
// tip by Euler's equations with the cylinder's inertia about the tip.
#pragma once

#include "avatar/dem/contact_model.h"
#include "avatar/dem/wall.h"

#include <Eigen/Geometry>

namespace avatar {

struct TiltingPlatenOptions {
  double radius_m = 7.5e-3;  ///< the 2018 study's platen
  double height_m = 11.4e-3;
  double density_kg_m3 = 2500.0;
  double damping = 0.3;  ///< local (non-viscous) damping of the moment, as for the grains
};

class TiltingPlaten {
 public:
  /// Face centre and unit normal into the specimen (downwards for a top platen); the ram tip is
  /// on the axis, height_m behind the face.
  TiltingPlaten(const TiltingPlatenOptions& options, const Eigen::Vector3d& faceCentre_m,
                const Eigen::Vector3d& faceNormal);

  /// The face as a plane wall with the platen's contact law, at the current pose and velocity.
  Wall faceWall(const ContactParameters& contact) const;
  /// Puts `wall` at the current face pose and motion (after advance()).
  void updateWall(Wall& wall) const;

  /// What moves (for checkpoints): the tip, the rotation since the start, the spin, the ram.
  struct State {
    Eigen::Vector3d tip_m, omega_rad_s, ramVelocity_m_s;
    Eigen::Quaterniond rotation;
  };
  State state() const { return {tip_m_, omega_rad_s_, ramVelocity_m_s_, rotation_}; }
  void restore(const State& s) {
    tip_m_ = s.tip_m;
    omega_rad_s_ = s.omega_rad_s;
    ramVelocity_m_s_ = s.ramVelocity_m_s;
    rotation_ = s.rotation;
  }
  /// The face centre when the platen was placed.
  const Eigen::Vector3d& startFace_m() const { return face0_m_; }

  /// The ram's velocity (m/s, world): the tip moves with it.
  void setRamVelocity(const Eigen::Vector3d& v_m_s) { ramVelocity_m_s_ = v_m_s; }
  /// One step: `force_N` acting at points whose total moment about the face centre is
  /// `momentAboutFace_Nm` (the grains on the face, plus what is fixed to it). The tip moves with
  /// the ram; the rotation about it follows I_tip dw/dt = M_tip - w x I_tip w.
  void advance(const Eigen::Vector3d& force_N, const Eigen::Vector3d& momentAboutFace_Nm,
               double dt_s);

  Eigen::Vector3d tip_m() const { return tip_m_; }
  Eigen::Vector3d faceCentre_m() const { return tip_m_ + rotation_ * (face0_m_ - tip0_m_); }
  Eigen::Vector3d faceNormal() const { return rotation_ * normal0_; }
  const Eigen::Quaterniond& rotation() const { return rotation_; }  ///< since the start
  const Eigen::Vector3d& angularVelocity_rad_s() const { return omega_rad_s_; }
  /// A point fixed to the platen: where it is now, from where it was at the start.
  Eigen::Vector3d carried_m(const Eigen::Vector3d& start_m) const {
    return tip_m_ + rotation_ * (start_m - tip0_m_);
  }
  Eigen::Vector3d velocityOf(const Eigen::Vector3d& p_m) const {
    return ramVelocity_m_s_ + omega_rad_s_.cross(p_m - tip_m_);
  }
  double tilt_rad() const;  ///< angle between the face normal now and at the start
  /// Displacement of the face centre across the loading axis since the start (m).
  Eigen::Vector3d lateralDisplacement_m() const;
  double mass_kg() const { return mass_kg_; }
  const TiltingPlatenOptions& options() const { return options_; }
  /// Inertia about the tip, in the platen frame (axial along the axis), kg m^2.
  const Eigen::Vector3d& inertiaAboutTip_kgm2() const { return inertiaTip_; }

 private:
  TiltingPlatenOptions options_;
  Eigen::Vector3d face0_m_, normal0_, tip0_m_, tip_m_;
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ramVelocity_m_s_ = Eigen::Vector3d::Zero();
  double mass_kg_ = 0.0;
  Eigen::Vector3d inertiaTip_;
  Eigen::Matrix3d frame0_;  ///< columns: two lateral axes and the axis (start pose)
};

}  // namespace avatar
