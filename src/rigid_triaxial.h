// The rigid form of the triaxial test (the 2016 study): frictionless rigid bottom and top platens
// and a rigid cylindrical wall whose radius a servo adjusts to hold the cell pressure. Isotropic
// compression drives both the top platen and the radius to the cell pressure; drained axial
// loading then moves the top platen down at a constant strain rate while the radius servo keeps
// sigma3. A first piece of the triaxial issue: no flexible membrane, no platen tilt yet.
#pragma once

#include "avatar/dem/simulation.h"

#include <iosfwd>
#include <memory>
#include <vector>

namespace avatar {

struct RigidTriaxialOptions {
  std::size_t grains = 200;
  std::size_t grainsAcross = 6;  ///< lattice sites across the initial diameter
  double cellPressure_Pa = 1e5;
  double maxWallSpeed_m_s = 0.05;    ///< servo: fastest platen or radius speed
  double servoGain = 1.0;            ///< speed = gain * maxSpeed * (sigma - target) / target
  double axialStrainRate_1_s = 1.0;  ///< loading: top platen speed / current height
  ContactParameters contact;         ///< grain-grain; walls are the same but frictionless
  /// Grain friction during isotropic compression (then `contact.friction` for loading): low
  /// packs dense, high packs loose. Negative: the loading friction throughout.
  double compactionFriction = -1.0;
  ContactMode mode = ContactMode::PerPair;
  /// Sphere avatars in closed form (NarrowPhaseOptions::analyticSpheres); false: through their
  /// level sets, as before 2026-12-20.
  bool analyticSpheres = true;
  double damping = 0.3;  ///< local damping during both phases
  uint32_t seed = 1;
};

/// What the lab measures on the boundaries, SI, compression positive.
struct TriaxialState {
  double height_m = 0.0, radius_m = 0.0;
  double sigma1_Pa = 0.0;  ///< top platen force / platen area
  double sigma3_Pa = 0.0;  ///< cylinder normal force / lateral area
  double volume_m3 = 0.0;
};

/// One row of the curves, strains from the start of axial loading.
struct TriaxialPoint {
  double axialStrain = 0.0;       ///< 1 - H / H0 (compression positive)
  double volumetricStrain = 0.0;  ///< (V - V0) / V0 (positive = dilation)
  double sigma1_Pa = 0.0, sigma3_Pa = 0.0;
  double cellPressure_Pa = 0.0;  ///< the applied one (sigma3 is what the specimen feels)
  /// The loading platen's force over the mean section (sigma1 in the rigid form; in the
  /// membrane form sigma1 is the specimen's, less what the membrane carries).
  double platenStress_Pa = 0.0;
  double stressRatio = 0.0;       ///< sigma1 / sigma3
  double q_Pa = 0.0, p_Pa = 0.0;  ///< sigma1 - sigma3, (sigma1 + 2 sigma3) / 3
  double porosity = 0.0;          ///< 1 - solid volume / enclosed volume
  double coordination = 0.0;      ///< 2 x touching grain pairs / grains
  double inertialNumber = 0.0;    ///< axial strain rate x d50 x sqrt(density / p)
  double platenTilt_rad = 0.0;    ///< membrane form: tilt of the loading platen
  double platenLateral_m = 0.0;   ///< membrane form: lateral displacement of the platen face
  /// The average stress from all contact forces (walls and membrane included) over the enclosed
  /// volume, sigma = sum F (x) d / V: its axial and mean radial components (filled by the run).
  double contactAxial_Pa = 0.0, contactRadial_Pa = 0.0;
};

/// Grains in a rigid cylinder of `radius_m` about the z axis between frictionless plane walls at
/// `bottom_m` and `top_m` (walls 0 = bottom, 1 = top, 2 = cylinder), time step the critical one.
Simulation specimenInside(std::vector<Body> bodies, const RigidTriaxialOptions& options,
                          double bottom_m, double top_m, double radius_m);

/// What the curves need of a specimen's grains, computed once (both forms use it).
struct SpecimenConstants {
  std::size_t grains = 0;
  double solid_m3 = 0.0;           ///< solid volume of all grains
  double meanDiameter_m = 0.0;     ///< mean equivalent diameter
  double meanDensity_kg_m3 = 0.0;  ///< mean grain density
};
SpecimenConstants specimenConstants(const std::vector<Body>& grains);

/// A row of the curves from the boundary state now and the height and volume at the start of
/// loading; coordination from the touching grain pairs, inertial number at the strain rate.
TriaxialPoint curvePoint(const TriaxialState& now, double h0_m, double v0_m3,
                         const SpecimenConstants& specimen, std::size_t touchingPairs,
                         double axialStrainRate_1_s);

/// Servo speed (m/s) of a boundary held at the cell pressure: positive moves it into the
/// specimen (stress below target), gain x relative error, capped at the maximum wall speed.
double servoSpeed_m_s(const RigidTriaxialOptions& options, double sigma_Pa);

/// The isotropic state is reached when, over a window of `steps` steps, both stresses' mean
/// relative errors are within `tolerance` and neither strays beyond 3 x tolerance: a packing
/// without friction keeps rearranging, so its stress fluctuates by a few percent about the target
/// and an every-step criterion would never be met.
class StressWindow {
 public:
  StressWindow(std::size_t steps, double tolerance)
      : steps_(std::max<std::size_t>(1, steps)), tolerance_(tolerance) {}
  /// Adds one step's relative errors; true at the end of a window that settled.
  bool add(double error1, double error3);

 private:
  std::size_t steps_, n_ = 0;
  double tolerance_, sum1_ = 0.0, sum3_ = 0.0, worst_ = 0.0;
};

class RigidTriaxial {
 public:
  /// Grains from `library` on a lattice inside the cylinder (no gravity: at 100 kPa it is
  /// negligible), walls 0 = bottom, 1 = top, 2 = cylinder.
  RigidTriaxial(const std::vector<AvatarPtr>& library, const RigidTriaxialOptions& options);
  /// Grains placed as given (from imaging or another run; `options.grains` is ignored): centred
  /// on the z axis, the platens and cylinder just clear of their nodes.
  RigidTriaxial(std::vector<Body> grains, const RigidTriaxialOptions& options);

  /// One step of isotropic compression (both servos).
  void stepIsotropic();
  /// Isotropic steps until sigma1 and sigma3 settle at the cell pressure (StressWindow over
  /// `calmSteps` steps, relative `tolerance`), at most `maxSteps`. Returns the steps taken;
  /// `reached` says whether it settled. `progress`: a line every 5,000 steps.
  std::size_t compactIsotropically(double tolerance, std::size_t calmSteps, std::size_t maxSteps,
                                   bool& reached, std::ostream* progress = nullptr);
  /// One step of axial loading (top platen at the strain rate, radius servo).
  void stepAxial();
  TriaxialState state() const;
  /// Marks the start of axial loading: strains are measured from here.
  void startLoading();
  /// Axial loading resumed from a checkpoint: the reference height and volume of its start.
  void resumeLoading(double h0_m, double v0_m3);
  double startHeight_m() const { return h0_m_; }
  double startVolume_m3() const { return v0_m3_; }
  /// The current point of the curves (after startLoading()).
  TriaxialPoint point() const;
  /// 1 - solid volume / enclosed volume, now.
  double porosity() const { return 1.0 - constants_.solid_m3 / state().volume_m3; }
  /// Solid volume of all grains, m^3.
  double solidVolume_m3() const { return constants_.solid_m3; }
  const SpecimenConstants& constants() const { return constants_; }
  Simulation& simulation() { return sim_; }
  const Simulation& simulation() const { return sim_; }

 private:
  RigidTriaxial(Simulation specimen, const RigidTriaxialOptions& options);
  RigidTriaxialOptions options_;
  Simulation sim_;
  double h0_m_ = 0.0, v0_m3_ = 0.0;
  SpecimenConstants constants_;
};

/// A generated specimen brought to the cell pressure at a target porosity by friction control:
/// the grains' friction during compaction is bisected in [0, 1] (frictionless packs densest,
/// high friction loosest), one fresh specimen per trial, until the porosity is within
/// `tolerance` or `maxTrials` are spent (the closest is kept). Throws std::runtime_error naming
/// the reachable range when the target lies outside it. `frictionUsed`: the compaction friction
/// of the specimen returned.
std::unique_ptr<RigidTriaxial> compactToPorosity(const std::vector<AvatarPtr>& library,
                                                 RigidTriaxialOptions options, double porosity,
                                                 double tolerance, int maxTrials,
                                                 double& frictionUsed,
                                                 std::ostream* progress = nullptr);

}  // namespace avatar
