#include "avatar/dem/diagnose/dem_simulator.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/triaxial_run.h"
#include "avatar/vdb/avatar_builders.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace avatar {

DemSimulator::DemSimulator(const DemSimulatorOptions& o, std::ostream* progress)
    : o_(o), progress_(progress) {
  if (o.frictionSteps.size() < 2)
    throw std::invalid_argument("DEM simulator: at least two compaction friction steps");
  AvatarOptions ao;
  ao.material.voxelSize_m = o.d50_m / o.voxelsPerDiameter;
  ao.material.density_kg_m3 = o.density_kg_m3;
  for (std::size_t k = 0; k < o.shapes; ++k) {
    // Spheres of D50 (1 +- 0.18): equal spheres crystallise in a small periodic cell.
    const double scale = o.shapes > 1 ? 0.82 + 0.36 * double(k) / double(o.shapes - 1) : 1.0;
    library_.push_back(o.shape == "sphere"
                           ? makeSphereAvatar(o.voxelsPerDiameter * scale, ao)
                           : makeIrregularGrain(o.voxelsPerDiameter, uint32_t(k + 1), ao));
  }
}

PeriodicTriaxialResult DemSimulator::periodic(const ContactParameters& contact, double pressure_Pa,
                                              double friction, double axialStrain, uint32_t seed) {
  PeriodicTriaxialOptions p;
  p.grains = o_.grains;
  p.cellPressure_Pa = pressure_Pa;
  p.contact = contact;
  p.compactionFriction = friction;
  p.axialStrain = axialStrain;
  p.axialStrainRate_1_s = o_.axialStrainRate_1_s;
  p.seed = seed;
  const auto key = std::make_tuple(pressure_Pa, std::lround(friction * 1000), seed);
  const auto known = packings_.find(key);
  if (known != packings_.end()) p.packing = &known->second;
  PeriodicTriaxialResult r = runPeriodicTriaxial(library_, p);
  if (known == packings_.end()) packings_[key] = r.packing;
  ++runs_;
  return r;
}

double DemSimulator::compactionFriction(double porosity, double pressure_Pa,
                                        const ContactParameters& contact) {
  std::vector<double>& curve = porosityCurves_[pressure_Pa];
  if (curve.empty()) {
    for (double friction : o_.frictionSteps) {
      // The isotropic state is what is wanted: loading stops at once.
      curve.push_back(periodic(contact, pressure_Pa, friction, 1e-4, 1).porosity0);
      if (progress_)
        *progress_ << "diagnose: compaction friction " << friction << " packs porosity "
                   << curve.back() << " at " << pressure_Pa << " Pa\n";
    }
  }
  // Porosity grows with the compaction friction (monotone within the scatter): interpolate to
  // the first step that reaches the target, or the loosest step.
  const std::vector<double>& f = o_.frictionSteps;
  if (porosity <= curve.front()) return f.front();
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (porosity <= curve[k]) {
      const double t = (porosity - curve[k - 1]) / std::max(curve[k] - curve[k - 1], 1e-9);
      return f[k - 1] + t * (f[k] - f[k - 1]);
    }
  return f[std::size_t(std::max_element(curve.begin(), curve.end()) - curve.begin())];
}

TriaxialCurves DemSimulator::operator()(const ModelSettings& model, const TestCondition& given,
                                        uint32_t seed) {
  // Measured cell pressures scatter by a percent about their nominal value (TMD7 101.6 kPa,
  // TMD12 101.0 kPa): simulated at two significant digits, so tests share packings.
  TestCondition test = given;
  const double decade = std::pow(10.0, std::floor(std::log10(test.cellPressure_Pa)) - 1);
  test.cellPressure_Pa = std::round(test.cellPressure_Pa / decade) * decade;
  const double friction = compactionFriction(test.porosity0, test.cellPressure_Pa, model.contact);
  const std::vector<double>& curve = porosityCurves_[test.cellPressure_Pa];
  // With a hundred grains the curve is monotone only within its scatter (0.421, 0.414, 0.426 at
  // friction 0.25, 0.5, 1 measured at 50 kPa): the reach is its extremes.
  const double lo = *std::min_element(curve.begin(), curve.end());
  const double hi = *std::max_element(curve.begin(), curve.end());
  if (test.porosity0 < lo || test.porosity0 > hi)
    clamped_[test.id] = std::clamp(test.porosity0, lo, hi);
  if (model.form == "periodic")
    return curvesOf(
        periodic(model.contact, test.cellPressure_Pa, friction, test.maxAxialStrain, seed).points);
  ++runs_;
  if (model.form != "rigid" && model.form != "membrane")
    throw std::invalid_argument("DEM simulator: unknown form " + model.form);
  TriaxialConfig c;
  c.form = model.form;
  c.shape = o_.shape;
  c.shapes = o_.shapes;
  c.d50_m = o_.d50_m;
  c.voxelsPerDiameter = o_.voxelsPerDiameter;
  c.density_kg_m3 = o_.density_kg_m3;
  c.axialStrain = test.maxAxialStrain;
  c.triaxial.grains = o_.cylinderGrains;
  c.triaxial.grainsAcross = 7;
  c.triaxial.cellPressure_Pa = test.cellPressure_Pa;
  c.triaxial.contact = model.contact;
  c.triaxial.compactionFriction = friction;
  c.triaxial.seed = seed;
  c.membrane.platenTilts = model.platenTilts;
  return curvesOf(runTriaxialCurves(c, 50, nullptr));
}

TestSimulator asTestSimulator(const std::shared_ptr<DemSimulator>& simulator) {
  return [simulator](const ModelSettings& m, const TestCondition& t, uint32_t seed) {
    return (*simulator)(m, t, seed);
  };
}

}  // namespace avatar
