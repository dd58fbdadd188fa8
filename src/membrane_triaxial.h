// The realistic form of the triaxial test (the 2018 study): the specimen prepared in the rigid
// form is fitted with a flexible membrane (membrane.h) at the cell pressure and loaded through a
// platen that tilts about the ram tip (tilting_platen.h); the bottom platen stays fixed. Volume
// is measured from the closed surface of the membrane and platens, the axial stress from the
// platen's force over the specimen's mean cross-section V / H, the radial stress from the
// membrane's contact forces.
#pragma once

#include "avatar/dem/membrane.h"
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/dem/tilting_platen.h"

#include <iosfwd>
#include <memory>

namespace avatar {

struct MembraneTriaxialOptions {
  /// Published values scaled with the specimen: sphere radius 0.22 / 0.34 of D50; platen radius
  /// 7.5 / 5 and height 11.4 / 5 of the specimen radius. Zero: those scaled defaults.
  double sphereRadius_m = 0.0;
  /// 0: the published 100 N/m, scaled by (sphere radius / 0.22 mm) (cell pressure / 100 kPa).
  double bondNormal_N_m = 0.0, bondShear_N_m = 0.0;
  double membraneDensity_kg_m3 = 960.0;
  ContactParameters membraneContact;  ///< k_n only (k_s = 0, frictionless): the 2018 values
  TiltingPlatenOptions platen;        ///< radius and height 0: scaled from the specimen
  ContactParameters platenContact;    ///< both platens
  bool platenTilts = true;            ///< false: the ram's motion only (for comparison)
};

/// Published contact laws of the 2018 study: membrane k_n = 3e4 N/m, k_s = 0; platens k_n =
/// 3e4 N/m, k_s = 2.7e4 N/m, mu = 0.5.
MembraneTriaxialOptions publishedMembraneOptions();

/// What a resumed membrane run needs beyond the simulation's checkpoint: the membrane's and the
/// platen's geometry when they were fitted, the platen's motion, and the loading reference.
struct MembraneResume {
  MembraneOptions membrane;
  TiltingPlatenOptions platen;
  Eigen::Vector3d platenStartFace_m = Eigen::Vector3d::Zero();
  TiltingPlaten::State platenState;
  double h0_m = 0.0, v0_m3 = 0.0;
};

class MembraneTriaxial {
 public:
  /// Takes over `prepared`'s grains (positions, velocities) at its isotropic state; with
  /// `resume`, the membrane and platen are rebuilt as they were (load the simulation's
  /// checkpoint next) and loading continues from `resume`'s reference.
  MembraneTriaxial(const RigidTriaxial& prepared, const RigidTriaxialOptions& rigid,
                   const MembraneTriaxialOptions& options, const MembraneResume* resume = nullptr);
  /// Everything but the simulation's checkpoint, for a resume.
  MembraneResume resumeState() const;
  MembraneTriaxial(const MembraneTriaxial&) = delete;
  MembraneTriaxial& operator=(const MembraneTriaxial&) = delete;

  /// Ram servo to the cell pressure (the membrane carries it laterally).
  void stepIsotropic();
  std::size_t compactIsotropically(double tolerance, std::size_t calmSteps, std::size_t maxSteps,
                                   bool& reached, std::ostream* progress = nullptr);
  /// The ram at the axial strain rate.
  void stepAxial();
  void startLoading();
  /// sigma1 = the platen's force over V / H, sigma3 = the cell pressure (what the servo and
  /// the ram's load cell see, each step).
  TriaxialState state() const;
  /// sigma1 and sigma3 = specimenStress_Pa(); the platen's stress and the cell pressure beside.
  TriaxialPoint point() const;
  /// The stresses the boundaries put on the specimen (Pa): the moments of the grains' contact
  /// forces with the platens and the membrane over V (axially sum f_z z, radially sum f . rho
  /// / 2). They differ from the platen's stress and the cell pressure by what the membrane itself
  /// carries (the lab's membrane correction: its hoop and axial stiffness, and its bumps, which
  /// hold grains like a rough wall) and by the pressure on the centre surface handed to grains
  /// nearer the axis; the contact-force stress of the grains equals them at equilibrium.
  struct SpecimenStress {
    double axial_Pa = 0.0, radial_Pa = 0.0;
  };
  SpecimenStress specimenStress_Pa() const;

  /// Grains whose centroid is outside the membrane (radially beyond the nearest membrane sphere)
  /// or beyond a platen face.
  std::size_t escapedGrains() const;
  std::size_t grains() const { return constants_.grains; }
  Simulation& simulation() { return *sim_; }
  const Simulation& simulation() const { return *sim_; }
  const Membrane& membrane() const { return *membrane_; }
  const TiltingPlaten& platen() const { return *platen_; }
  double solidVolume_m3() const { return constants_.solid_m3; }

 private:
  void step(const Eigen::Vector3d& ramVelocity_m_s);
  RigidTriaxialOptions rigid_;
  MembraneTriaxialOptions options_;
  std::unique_ptr<Membrane> membrane_;
  std::unique_ptr<TiltingPlaten> platen_;
  std::unique_ptr<Simulation> sim_;
  std::vector<std::size_t> topRow_;
  SpecimenConstants constants_;  ///< of the grains taken over (the prepared specimen's)
  double h0_m_ = 0.0, v0_m3_ = 0.0;
};

}  // namespace avatar
