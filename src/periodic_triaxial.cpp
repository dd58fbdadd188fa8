#include "avatar/dem/periodic_triaxial.h"

#include "avatar/dem/periodic_packing.h"
#include "avatar/dem/step_benchmark.h"

#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>

namespace avatar {
namespace {

// The cell's stress: the contact-force average over its volume, compression positive.
struct CellStress {
  double axial, lateral;
};

CellStress cellStress(const Simulation& sim) {
  const Eigen::Matrix3d s = sim.contactStress_Pa();
  return {s(2, 2), 0.5 * (s(0, 0) + s(1, 1))};
}

}  // namespace

PeriodicTriaxialResult runPeriodicTriaxial(const std::vector<AvatarPtr>& library,
                                           const PeriodicTriaxialOptions& o,
                                           std::ostream* progress) {
  if (library.empty()) throw std::invalid_argument("periodic triaxial: no avatars");
  if (o.grains < 8) throw std::invalid_argument("periodic triaxial: at least 8 grains");
  if (!(o.cellPressure_Pa > 0) || !(o.axialStrainRate_1_s > 0) || !(o.axialStrain > 0))
    throw std::invalid_argument(
        "periodic triaxial: cell pressure, strain rate and axial strain must be positive");
  // Isotropic compression by the tested periodic packing (servo at the pressure, compaction
  // friction, then the loading friction until at rest), at the critical time step of the grains.
  std::map<std::string, AvatarPtr> avatars;
  std::vector<std::string> ids;
  std::vector<Body> probe;
  for (std::size_t k = 0; k < library.size(); ++k) {
    ids.push_back("a" + std::to_string(k));
    avatars[ids.back()] = library[k];
    probe.push_back(makeBody(library[k], Eigen::Vector3d(10.0 * double(k), 0, 0),
                             Eigen::Quaterniond::Identity()));
  }
  SimulationOptions so;
  so.contact = o.contact;
  so.narrowPhase.mode = o.contactMode;
  so.damping = {Damping::Kind::NonViscous, o.damping};
  if (probe.size() == 1)
    probe.push_back(
        makeBody(library[0], Eigen::Vector3d(10, 0, 0), Eigen::Quaterniond::Identity()));
  const double dt = o.timeStepFraction * Simulation(probe, so).criticalTimeStep_s();
  PeriodicPackingOptions po;
  po.grains = o.grains;
  po.pressure_Pa = o.cellPressure_Pa;
  po.contact = o.contact;
  po.compactionFriction = o.compactionFriction;
  po.targetPorosity = o.targetPorosity;
  po.timeStep_s = dt;
  po.maxStrainRate_1_s = o.maxServoRate_1_s;
  po.maxSteps = o.maxIsotropicSteps;
  po.seed = o.seed;
  po.contactMode = o.contactMode;
  po.progress = progress;
  PeriodicTriaxialResult out;
  PeriodicPacking packing;
  if (o.packing) {
    packing.state = *o.packing;
    packing.pressure_Pa = o.cellPressure_Pa;
  } else {
    packing = packPeriodic(library, ids, po);
    out.isotropicSteps = packing.steps;
    out.compactionAtRest = packing.compactionAtRest;
  }
  if (!packing.state.periodicCell_m)
    throw std::invalid_argument("periodic triaxial: the packing given has no periodic cell");
  if (std::abs(packing.pressure_Pa - o.cellPressure_Pa) > 0.05 * o.cellPressure_Pa)
    throw std::runtime_error("periodic triaxial: the packing reached " +
                             std::to_string(packing.pressure_Pa) + " Pa of " +
                             std::to_string(o.cellPressure_Pa) + " Pa in " +
                             std::to_string(o.maxIsotropicSteps) +
                             " steps; raise max_isotropic_steps or max_servo_rate_1_s");
  const std::vector<Body> bodies = bodiesFromState(packing.state, avatars);
  const SpecimenConstants constants = specimenConstants(bodies);
  so.timeStep_s = dt;
  Simulation sim(bodies, so);
  PeriodicCell cell;
  cell.enabled = true;
  cell.size_m = *packing.state.periodicCell_m;
  cell.maxStrainRate_1_s = o.maxServoRate_1_s;
  cell.servoGain = o.servoGain;
  cell.stressControlled = {true, true, true};
  cell.targetStress_Pa = Eigen::Vector3d::Constant(o.cellPressure_Pa);
  sim.setPeriodicCell(cell);
  // The packing's contacts found again (their shear history starts anew: the grains are at rest);
  // a reused packing settles to this contact law under a gentle servo.
  const std::size_t settle = o.packing ? o.resettleSteps : 50;
  if (o.packing) {
    sim.periodicCell().maxStrainRate_1_s = 2.0 * o.axialStrainRate_1_s;
    sim.periodicCell().servoGain = o.lateralServoGain;
  }
  for (std::size_t n = 0; n < settle; ++n) sim.step();
  out.isotropicSteps += settle;
  out.packing = packing.state;

  // Loading: z shortened at the strain rate, x and y held at the cell pressure.
  PeriodicCell& loading = sim.periodicCell();
  loading.stressControlled = {true, true, false};
  loading.strainRate_1_s.z() = -o.axialStrainRate_1_s;
  // The lateral servo no faster than twice the axial rate (a triaxial specimen's lateral strain
  // rate is below the axial one): at the packing's 30/s it rings and loses the pressure.
  loading.maxStrainRate_1_s = std::min(o.maxServoRate_1_s, 2.0 * o.axialStrainRate_1_s);
  // A proportional servo lags by rate / (gain max rate): about half the axial rate laterally
  // needs a gain of 20 to stay within ~1 %.
  loading.servoGain = o.lateralServoGain;
  const double h0 = loading.size_m.z(), v0 = loading.volume_m3();
  auto point = [&] {
    const CellStress s = cellStress(sim);
    TriaxialState state;
    state.height_m = sim.periodicCell().size_m.z();
    state.volume_m3 = sim.periodicCell().volume_m3();
    state.radius_m = 0.0;
    state.sigma1_Pa = s.axial;
    state.sigma3_Pa = s.lateral;
    TriaxialPoint p =
        curvePoint(state, h0, v0, constants, sim.statistics().touchingPairs, o.axialStrainRate_1_s);
    p.cellPressure_Pa = o.cellPressure_Pa;
    p.platenStress_Pa = s.axial;
    p.contactAxial_Pa = s.axial;
    p.contactRadial_Pa = s.lateral;
    return p;
  };
  out.points.push_back(point());
  out.porosity0 = out.points.back().porosity;
  const std::vector<Eigen::Quaterniond> start = grainOrientations(sim.bodies());
  while (out.points.back().axialStrain < o.axialStrain) {
    sim.step();
    if (++out.loadingSteps % o.stepsPerPoint == 0) out.points.push_back(point());
  }
  out.grainRotation_rad = grainRotationAngles_rad(start, sim.bodies());
  return out;
}

}  // namespace avatar
