// The LS-DEM side of a diagnosis: a TestSimulator that runs a measured test's conditions with a
// model. Grain-scale mechanisms run as the periodic element test (periodic_triaxial.h: about a
// hundred grains, no boundaries); boundary mechanisms (membrane, platen rotation) as the
// cylindrical test of triaxial_run.h, from a rigid isotropic packing kept per test and seed. A
// test's initial porosity is matched by the compaction friction, read off a porosity-friction
// curve packed once per cell pressure; in the periodic cell each realisation is then densified
// to it by a friction ramp (a hundred grains pack +-0.015 about the curve from seed to seed,
// more than the difference between a dense and a loose test); porosities beyond what the
// avatars can pack are clamped and reported. With the sand's void ratio range, a test is matched
// by its relative density onto what the avatars pack instead (DemSimulatorOptions::maxVoidRatio).
#pragma once

#include "avatar/dem/diagnose/diagnosis.h"
#include "avatar/dem/periodic_triaxial.h"
#include "avatar/dem/triaxial_config.h"

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace avatar {

struct DemSimulatorOptions {
  std::size_t grains = 100;          ///< periodic cell
  std::size_t cylinderGrains = 300;  ///< boundary mechanisms
  /// sphere (polydisperse, +-18 %) | irregular (graded alike) | sand: grains generated to the
  /// shape statistics of the Sand Atlas table `grainSource` (graded alike) | given: the avatars
  /// of the folder `grainSource` (the sand's own, at their own size; d50_m, shapes and
  /// voxelsPerDiameter do not apply to them). grain_library.h.
  std::string shape = "sphere";
  std::string grainSource;
  std::size_t shapes = 4;  ///< distinct generated avatars (not for given ones)
  double d50_m = 3.4e-4;
  double voxelsPerDiameter = 8.0;
  double density_kg_m3 = 2650.0;
  double axialStrainRate_1_s = 15.0;  ///< periodic cell: inertial number ~8e-4 at 100 kPa
  /// Cylinder (boundary mechanisms): the periodic cell's inertial number, so that a boundary
  /// candidate and the baseline are loaded alike. Measured (300-sphere membrane cylinder,
  /// porosity 0.48, 100 kPa, to 8 %): 15 /s against 5 /s (the triaxial verb's default) gave a
  /// peak stress ratio 3.5 % and 10 % higher on seeds 1 and 2, whose peaks differ by 25 %, the
  /// same final volumetric strain on seed 2, and loading in a third of the steps.
  double cylinderStrainRate_1_s = 15.0;
  std::vector<double> frictionSteps = {0.0, 0.1, 0.25, 0.5, 1.0};  ///< of the porosity curve
  /// Periodic cell: steps a reused packing settles under a model's law before loading.
  std::size_t resettleSteps = 2000;
  double maxServoRate_1_s = 50.0;  ///< periodic cell: the packing servo's fastest strain rate
  /// Periodic cell: steps a packing may take to reach the cell pressure (elongated grains, which
  /// start from a sparse lattice and jam slowly, may need more than spheres).
  std::size_t maxIsotropicSteps = 100000;
  /// Periodic cell: > 0, each realisation is compacted looser than its test's porosity, then
  /// densified by lowering its friction (PeriodicPackingOptions::targetPorosity) to that
  /// porosity; a miss beyond this (a seed that packs denser than the target even compacted
  /// loose) is noted. 0: the curve's compaction friction for every seed.
  double porosityTolerance = 0.003;
  /// The measured sand's void ratio range (minimum, maximum; both 0: off). When set, a test's
  /// density is matched by its relative density I_D = (e_max - e0) / (e_max - e_min) instead of
  /// its porosity: I_D 1 is the avatars' densest packing at the test's pressure (the porosity
  /// curve's lowest, frictionless compaction), I_D 0 their loosest (its highest). Spheres pack no
  /// looser than porosity 0.42 at a hundred grains, a sand like the Karlsruhe fine sand's as
  /// loose as 0.50 (e 1.0): its porosities would all clamp to the loosest packing.
  double minVoidRatio = 0.0, maxVoidRatio = 0.0;
  /// Contacts of the periodic cell and the cylinders (narrow_phase.h). Unset: per node for
  /// "sand" and "given" grains, per pair (spheres in closed form) for generic ones
  /// (contactModeOf). Elongated grains with one contact per pair stay agitated and do not pack
  /// (PeriodicPackingOptions::contactMode); per node k_n is each node's stiffness.
  std::optional<ContactMode> contactMode;
};

/// The contact mode a simulator with these options runs: `contactMode`, or the shape's.
ContactMode contactModeOf(const DemSimulatorOptions& options);

/// The porosity of relative density I_D = (eMax - e0) / (eMax - eMin), e0 = porosity / (1 -
/// porosity), between `loosest` (I_D 0) and `densest` (I_D 1) porosities, linear in I_D; beyond
/// the void ratio range it extrapolates (the caller clamps).
double porosityAtRelativeDensity(double porosity, double minVoidRatio, double maxVoidRatio,
                                 double densest, double loosest);

/// Every option on one line: what a checkpoint of this simulator's runs is valid for (a grain
/// source by its content's fingerprint, not its path).
std::string describe(const DemSimulatorOptions& options);

class DemSimulator {
 public:
  explicit DemSimulator(const DemSimulatorOptions& options, std::ostream* progress = nullptr);
  /// One realisation; throws UnsupportedModel for a form or shape it cannot run.
  TriaxialCurves operator()(const ModelSettings& model, const TestCondition& test, uint32_t seed);
  /// The porosity packed at each of the options' frictionSteps at `pressure_Pa` (seed 1), packed
  /// on first use.
  const std::vector<double>& porosityCurve(double pressure_Pa);
  /// The compaction friction that packs `porosity` at `pressure_Pa` (clamped to the curve).
  double compactionFriction(double porosity, double pressure_Pa);
  /// Realisation `seed`'s isotropic packing for a test at `porosity` and `pressure_Pa` (packed
  /// on first use): the curve's compaction friction, or with porosityTolerance the friction ramp
  /// to the porosity (clamped to the curve's reach).
  const GrainState& realisationPacking(double porosity, double pressure_Pa, uint32_t seed);
  double realisationPorosity(double porosity, double pressure_Pa, uint32_t seed);
  /// How far a seed's porosity at one compaction friction strays from the curve's (seed 1's):
  /// +-0.015 at 100 spheres. The friction ramp starts this much looser than its target.
  static constexpr double kSeedPorosityScatter = 0.02;
  /// The cylinder's porosity (rigid isotropic state, realisation `seed`) at each of the
  /// options' frictionSteps at `pressure_Pa`, packed on first use. Its wall keeps it looser than
  /// the periodic cell at the same friction (measured: 0.04-0.06), so a boundary candidate's
  /// cylinder is matched to its test on this curve, not the periodic one.
  std::vector<double> cylinderPorosityCurve(double pressure_Pa, uint32_t seed = 1);
  /// The porosity a cylinder for a test of measured `porosity` is packed at: itself, or with a
  /// void ratio range its relative density's on the cylinder's reach (before clamping to it).
  double cylinderPorosity(double porosity, double pressure_Pa);
  /// The porosity of realisation `seed`'s cylinder for a test of measured `porosity` (packed on
  /// first use): cylinderPorosity's, clamped to the curve's reach, within what the secant
  /// search on the seed's own curve finds.
  double realisationCylinderPorosity(double porosity, double pressure_Pa, uint32_t seed);
  /// The porosity a test of measured `porosity` is simulated at (at the simulated pressure):
  /// itself, or with a void ratio range its relative density's (before clamping to the reach).
  double simulatedPorosity(double porosity, double pressure_Pa);
  /// Porosity targets that were out of the avatars' reach (test id -> reachable bound); a
  /// model of another shape's as "id (SHAPE avatars)", a cylinder's as "id (cylinder)".
  std::map<std::string, double> clamped() const;
  /// With a void ratio range: each test's relative-density porosity (test id -> porosity), a
  /// model of another shape's as "id (SHAPE avatars)", a cylinder's as "id (cylinder)".
  std::map<std::string, double> matched() const;
  /// The periodic cell's avatars (the cylinder's too for sand and given grains).
  const std::vector<AvatarPtr>& grains() const { return library_; }
  /// Simulations and packings run, those of other shapes included.
  std::size_t runs() const;

  /// Everything later runs depend on, as named number lists for a diagnosis checkpoint: the
  /// porosity-friction curves, the isotropic packings (the most costly part of a run) and the
  /// clamped porosities, those of another shape's models under "shape@SHAPE@". restoreState
  /// takes them back, so that a resumed diagnosis simulates what
  /// the interrupted one would have; it throws std::runtime_error for a list it cannot read.
  std::map<std::string, std::vector<double>> state() const;
  void restoreState(const std::map<std::string, std::vector<double>>& state);

 private:
  DemSimulatorOptions o_;
  std::ostream* progress_;
  std::vector<AvatarPtr> library_;
  std::vector<AvatarPtr> cylinderLibrary_;  ///< the cylinder's avatars (specimenLibrary)
  std::map<double, std::vector<double>> porosityCurves_;  ///< pressure -> porosity per step
  std::map<std::string, double> clamped_;
  std::map<std::string, double> matched_;
  /// Isotropic packings by (pressure, compaction friction in 1/1000, seed, target porosity of
  /// the friction ramp or 0): packed once with the reference law, then re-settled with each
  /// model's contact law (packing is most of a run's steps).
  std::map<std::tuple<double, long, uint32_t, double>, GrainState> packings_;
  /// The isotropic packing of (pressure, compaction friction, seed[, ramp target]), packed once
  /// with the reference contact law.
  const GrainState& packing(double pressure_Pa, double friction, uint32_t seed,
                            double targetPorosity = 0.0);
  double porosityOf(const GrainState& packing) const;
  /// The cylinder's rigid isotropic state at (pressure, compaction friction in 1/1000, seed),
  /// packed once with the reference law from the lattice, as the periodic packings are; each
  /// model's law re-settles it (compressing each run from the lattice took 15,000-35,000 of a
  /// 300-grain run's steps; the re-settling 2,500-4,000).
  std::map<std::tuple<double, long, uint32_t>, GrainState> cylinderPackings_;
  /// The porosity of each cylinder packing (same keys), packed from 2026-12-21 on.
  std::map<std::tuple<double, long, uint32_t>, double> cylinderPorosities_;
  /// Cylinder tests' relative-density porosities and clamped targets (test id -> porosity).
  std::map<std::string, double> cylinderMatched_, cylinderClamped_;
  const GrainState& cylinderPacking(double pressure_Pa, double friction, uint32_t seed);
  /// The compaction friction that packs realisation `seed`'s cylinder to `target` (clamped to
  /// its curve's reach), within the porosityTolerance where four secant steps find it.
  double cylinderFriction(double target, double pressure_Pa, uint32_t seed);
  /// The porosity of the cylinder packing of (pressure, friction, seed), packed where it is not
  /// known (a packing of a checkpoint from before porosities were kept is packed again).
  double cylinderPackingPorosity(double pressure_Pa, double friction, uint32_t seed);
  TriaxialConfig cylinderConfig(const ModelSettings& model, double pressure_Pa, double friction,
                                double axialStrain, uint32_t seed) const;
  /// The lowest and highest porosity of the curve at `pressure_Pa`: what the avatars can pack.
  std::pair<double, double> porosityReach(double pressure_Pa);
  PeriodicTriaxialOptions periodicOptions(const ContactParameters& contact, double pressure_Pa,
                                          double friction, double axialStrain, uint32_t seed) const;
  PeriodicTriaxialResult periodic(const ContactParameters& contact, double pressure_Pa,
                                  const GrainState& start, double axialStrain, uint32_t seed);
  std::size_t runs_ = 0;
  /// Models of another shape (ModelSettings::shape) run in a simulator of these options but
  /// that shape: its own avatars, porosity reach (irregular grains pack denser frictionless and
  /// looser frictional than spheres) and packings.
  std::map<std::string, std::unique_ptr<DemSimulator>> otherShapes_;
  /// Pressures whose porosity curve failed (pressure -> the error): every later run at that
  /// pressure fails at once with it instead of packing the curve again (a failed curve of 300
  /// sand-like grains cost 15 minutes per try).
  std::map<double, std::string> failedCurves_;
  /// Warns once (progress) where the periodic cell will be too small for the avatars.
  void warnOfSmallCell(double axialStrain);
  bool warnedOfSmallCell_ = false;
  DemSimulator& ofShape(const std::string& shape);
};

/// The simulator as the TestSimulator the diagnosis calls (shares `simulator`).
TestSimulator asTestSimulator(const std::shared_ptr<DemSimulator>& simulator);

}  // namespace avatar
