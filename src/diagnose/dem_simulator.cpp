#include "avatar/dem/diagnose/dem_simulator.h"

#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/step_benchmark.h"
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
  library_ = diagnosisGrains({o.shape, o.grainSource}, o.shapes, o.d50_m, o.voxelsPerDiameter,
                             o.density_kg_m3);
  // The cylinder's avatars: as the triaxial verb makes them for generated spheres and irregular
  // grains (what earlier checkpoints' cylinders hold), the sand's shape or own avatars as the
  // periodic cell's.
  cylinderLibrary_ = o.shape == "sphere" || o.shape == "irregular"
                         ? specimenLibrary(cylinderConfig({}, 1e5, 0.0, 0.0, 1))
                         : library_;
}

DemSimulator& DemSimulator::ofShape(const std::string& shape) {
  const auto known = otherShapes_.find(shape);
  if (known != otherShapes_.end()) return *known->second;
  DemSimulatorOptions o = o_;
  o.shape = shape;
  auto made = std::make_unique<DemSimulator>(o, progress_);  // throws for an unknown shape
  return *(otherShapes_[shape] = std::move(made));
}

namespace {

std::map<std::string, double> withOtherShapes(
    const std::map<std::string, double>& own, const std::map<std::string, double>& cylinders,
    const std::map<std::string, std::unique_ptr<DemSimulator>>& others,
    std::map<std::string, double> (DemSimulator::*of)() const) {
  std::map<std::string, double> out = own;
  for (const auto& [id, porosity] : cylinders) out[id + " (cylinder)"] = porosity;
  for (const auto& [shape, simulator] : others)
    for (const auto& [id, porosity] : ((*simulator).*of)())
      out[id + " (" + shape + " avatars)"] = porosity;
  return out;
}

// The first step of a porosity-friction curve whose porosity reaches `porosity`: 0 at or below
// the first step's, curve.size() where none does.
std::size_t firstStepReaching(const std::vector<double>& curve, double porosity) {
  if (porosity <= curve.front()) return 0;
  std::size_t k = 1;
  while (k < curve.size() && curve[k] < porosity) ++k;
  return k;
}

// The compaction friction that packs `porosity` on a porosity-friction curve: porosity grows
// with the friction (monotone within the scatter), so interpolate to the first step that reaches
// the target, or take the loosest step.
double frictionOnCurve(const std::vector<double>& curve, const std::vector<double>& f,
                       double porosity) {
  const std::size_t k = firstStepReaching(curve, porosity);
  if (k == 0) return f.front();
  if (k == curve.size())
    return f[std::size_t(std::max_element(curve.begin(), curve.end()) - curve.begin())];
  const double t = (porosity - curve[k - 1]) / std::max(curve[k] - curve[k - 1], 1e-9);
  return f[k - 1] + t * (f[k] - f[k - 1]);
}

}  // namespace

std::map<std::string, double> DemSimulator::clamped() const {
  return withOtherShapes(clamped_, cylinderClamped_, otherShapes_, &DemSimulator::clamped);
}

std::map<std::string, double> DemSimulator::matched() const {
  return withOtherShapes(matched_, cylinderMatched_, otherShapes_, &DemSimulator::matched);
}

std::size_t DemSimulator::runs() const {
  std::size_t n = runs_;
  for (const auto& [shape, simulator] : otherShapes_) n += simulator->runs();
  return n;
}

namespace {

double largestBoundingRadius_m(const std::vector<AvatarPtr>& library) {
  double reach = 0.0;
  for (const AvatarPtr& a : library) reach = std::max(reach, a->boundingRadius_m());
  return reach;
}

// runPeriodicTriaxial, its failures told in the diagnosis's terms: a cell too small for the
// avatars is the user's grain count to change (elongated grains, a sand's L up to twice D, need
// several times the spheres' cell), a packing short of steps --max-isotropic-steps.
PeriodicTriaxialResult runCell(const std::vector<AvatarPtr>& library,
                               const PeriodicTriaxialOptions& p) {
  try {
    return runPeriodicTriaxial(library, p);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind("periodic cell: side", 0) == 0) {
      throw std::runtime_error("DEM simulator: " + what + ": " + std::to_string(p.grains) +
                               " grains make too small a cell for these avatars (largest "
                               "bounding radius " +
                               std::to_string(largestBoundingRadius_m(library)) +
                               " m); give more grains (--grains)");
    }
    if (what.find("raise max_isotropic_steps") != std::string::npos)
      throw std::runtime_error(what + " (avatar diagnose: --max-isotropic-steps)");
    throw;
  }
}

}  // namespace

const GrainState& DemSimulator::packing(double pressure_Pa, double friction, uint32_t seed,
                                        double targetPorosity) {
  const auto key = std::make_tuple(pressure_Pa, std::lround(friction * 1000), seed, targetPorosity);
  const auto known = packings_.find(key);
  if (known != packings_.end()) return known->second;
  // One reference contact law for every packing (ContactParameters' defaults: linear, 1e5 N/m,
  // overlaps below 0.1 % of D50 up to 200 kPa), whichever model asks first; each model then
  // re-settles it under its own law. With the first model's law, a soft calibration point
  // (5.7e3 N/m) packed every compaction friction to porosity 0.383 at 200 kPa, and the
  // porosity curve depended on the order of the calls.
  // 1e-4 strain: the isotropic state is what is wanted, loading stops at once.
  PeriodicTriaxialOptions p =
      periodicOptions(ContactParameters(), pressure_Pa, friction, 1e-4, seed);
  p.targetPorosity = targetPorosity;
  ++runs_;
  const PeriodicTriaxialResult made = runCell(library_, p);
  if (!made.compactionAtRest && progress_)
    *progress_ << "diagnose: warning: the packing at " << pressure_Pa << " Pa, compaction friction "
               << friction << ", seed " << seed << " did not come to rest in half of "
               << o_.maxIsotropicSteps
               << " steps; the loading friction finished it, so its porosity is not the "
                  "compaction friction's (give more --max-isotropic-steps)\n";
  return packings_[key] = made.packing;
}

PeriodicTriaxialOptions DemSimulator::periodicOptions(const ContactParameters& contact,
                                                      double pressure_Pa, double friction,
                                                      double axialStrain, uint32_t seed) const {
  PeriodicTriaxialOptions p;
  p.grains = o_.grains;
  p.cellPressure_Pa = pressure_Pa;
  p.contact = contact;
  p.compactionFriction = friction;
  p.axialStrain = axialStrain;
  p.axialStrainRate_1_s = o_.axialStrainRate_1_s;
  p.seed = seed;
  p.resettleSteps = o_.resettleSteps;
  p.maxServoRate_1_s = o_.maxServoRate_1_s;
  p.maxIsotropicSteps = o_.maxIsotropicSteps;
  p.contactMode = contactModeOf(o_);
  return p;
}

double DemSimulator::porosityOf(const GrainState& packing) const {
  double solid = 0.0;
  for (const GrainPlacement& g : packing.grains)
    solid += library_.at(std::stoul(g.avatarId.substr(1)))->volume_m3();  // ids a0, a1, ...
  return 1.0 - solid / packing.periodicCell_m->prod();
}

PeriodicTriaxialResult DemSimulator::periodic(const ContactParameters& contact, double pressure_Pa,
                                              const GrainState& start, double axialStrain,
                                              uint32_t seed) {
  // The compaction friction is the packing's, which is given.
  PeriodicTriaxialOptions p = periodicOptions(contact, pressure_Pa, 0.0, axialStrain, seed);
  p.packing = &start;
  ++runs_;
  return runCell(library_, p);
}

void DemSimulator::warnOfSmallCell(double axialStrain) {
  if (warnedOfSmallCell_ || !progress_) return;
  // The cell at porosity 0.3 (denser than any packing here) shortened by the axial strain
  // against the four largest bounding radii the contact search needs (the skin left out): a
  // lower bound, so a warning means the run will fail, after minutes of packing.
  double volume = 0.0;
  for (const AvatarPtr& a : library_) volume += a->volume_m3() / double(library_.size());
  const double reach = largestBoundingRadius_m(library_);
  const double side = std::cbrt(double(o_.grains) * volume / 0.7) * (1.0 - axialStrain);
  if (side < 4.0 * reach) {
    warnedOfSmallCell_ = true;
    *progress_ << "diagnose: warning: " << o_.grains << " grains make a periodic cell about "
               << side << " m across at " << axialStrain << " axial strain, less than the "
               << 4.0 * reach
               << " m (four of the largest bounding radii) the contact search needs; give "
                  "about "
               << std::ceil(double(o_.grains) * std::pow(4.0 * reach / side, 3.0))
               << " or more (--grains)\n";
  }
}

const std::vector<double>& DemSimulator::porosityCurve(double pressure_Pa) {
  const auto known = porosityCurves_.find(pressure_Pa);
  if (known != porosityCurves_.end()) return known->second;
  const auto failed = failedCurves_.find(pressure_Pa);
  if (failed != failedCurves_.end()) throw std::runtime_error(failed->second);
  std::vector<double> curve;
  try {
    for (double friction : o_.frictionSteps) {
      curve.push_back(porosityOf(packing(pressure_Pa, friction, 1)));
      if (progress_)
        *progress_ << "diagnose: compaction friction " << friction << " packs porosity "
                   << curve.back() << " at " << pressure_Pa << " Pa (" << o_.shape << " avatars)\n";
    }
  } catch (const std::runtime_error& e) {
    // Kept whole or not at all (a partial curve would be taken for a complete one).
    failedCurves_[pressure_Pa] =
        "the porosity curve at " + std::to_string(pressure_Pa) + " Pa: " + e.what();
    throw std::runtime_error(failedCurves_[pressure_Pa]);
  }
  return porosityCurves_[pressure_Pa] = curve;
}

double DemSimulator::compactionFriction(double porosity, double pressure_Pa) {
  return frictionOnCurve(porosityCurve(pressure_Pa), o_.frictionSteps, porosity);
}

std::vector<double> DemSimulator::cylinderPorosityCurve(double pressure_Pa, uint32_t seed) {
  std::vector<double> curve;
  for (double friction : o_.frictionSteps)
    curve.push_back(cylinderPackingPorosity(pressure_Pa, friction, seed));
  return curve;
}

double DemSimulator::cylinderFriction(double target, double pressure_Pa, uint32_t seed) {
  // The seed's own curve, then secant steps between the packings that bracket the target: at
  // one friction, 100-grain cylinders of two seeds packed 0.02 apart (0.469 and 0.505 at
  // friction 0.55 read off seed 1's curve for 0.486), as the periodic cells do; a cylinder
  // packing of spheres takes seconds.
  const std::vector<double> curve = cylinderPorosityCurve(pressure_Pa, seed);
  const std::vector<double>& f = o_.frictionSteps;
  const std::size_t k = firstStepReaching(curve, target);
  if (k == 0 || k == curve.size()) return frictionOnCurve(curve, f, target);  // an end step
  double fLo = f[k - 1], nLo = curve[k - 1], fHi = f[k], nHi = curve[k];
  double best = std::abs(nLo - target) < std::abs(nHi - target) ? fLo : fHi;
  double bestMiss = std::min(std::abs(nLo - target), std::abs(nHi - target));
  for (int step = 0; step < 4 && bestMiss > o_.porosityTolerance && fHi - fLo > 2e-3; ++step) {
    const double friction = fLo + (target - nLo) / std::max(nHi - nLo, 1e-9) * (fHi - fLo);
    const double n = cylinderPackingPorosity(pressure_Pa, friction, seed);
    if (std::abs(n - target) < bestMiss) {
      best = friction;
      bestMiss = std::abs(n - target);
    }
    // Porosity grows with the friction within the scatter: keep the bracket where it holds.
    if (n < target && friction > fLo) {
      fLo = friction;
      nLo = n;
    } else if (n >= target && friction < fHi) {
      fHi = friction;
      nHi = n;
    } else {
      break;
    }
  }
  return best;
}

double DemSimulator::realisationCylinderPorosity(double porosity, double pressure_Pa,
                                                 uint32_t seed) {
  const double friction =
      cylinderFriction(cylinderPorosity(porosity, pressure_Pa), pressure_Pa, seed);
  return cylinderPackingPorosity(pressure_Pa, friction, seed);
}

double DemSimulator::cylinderPackingPorosity(double pressure_Pa, double friction, uint32_t seed) {
  const auto key = std::make_tuple(pressure_Pa, std::lround(friction * 1000), seed);
  const auto known = cylinderPorosities_.find(key);
  if (known != cylinderPorosities_.end()) return known->second;
  // A packing restored from a checkpoint of before its porosity was kept is packed again.
  cylinderPackings_.erase(key);
  cylinderPacking(pressure_Pa, friction, seed);
  return cylinderPorosities_.at(key);
}

double DemSimulator::cylinderPorosity(double porosity, double pressure_Pa) {
  if (!(o_.maxVoidRatio > o_.minVoidRatio)) return porosity;
  const std::vector<double> curve = cylinderPorosityCurve(pressure_Pa);
  const auto [densest, loosest] = std::minmax_element(curve.begin(), curve.end());
  return porosityAtRelativeDensity(porosity, o_.minVoidRatio, o_.maxVoidRatio, *densest, *loosest);
}

std::pair<double, double> DemSimulator::porosityReach(double pressure_Pa) {
  // With a hundred grains the curve is monotone only within its scatter (0.421, 0.414, 0.426 at
  // friction 0.25, 0.5, 1 measured at 50 kPa): the reach is its extremes.
  const std::vector<double>& curve = porosityCurve(pressure_Pa);
  const auto [lo, hi] = std::minmax_element(curve.begin(), curve.end());
  return {*lo, *hi};
}

double porosityAtRelativeDensity(double porosity, double minVoidRatio, double maxVoidRatio,
                                 double densest, double loosest) {
  const double voidRatio = porosity / (1.0 - porosity);
  const double relativeDensity = (maxVoidRatio - voidRatio) / (maxVoidRatio - minVoidRatio);
  return loosest - relativeDensity * (loosest - densest);
}

double DemSimulator::simulatedPorosity(double porosity, double pressure_Pa) {
  if (!(o_.maxVoidRatio > o_.minVoidRatio)) return porosity;
  const auto [densest, loosest] = porosityReach(pressure_Pa);
  return porosityAtRelativeDensity(porosity, o_.minVoidRatio, o_.maxVoidRatio, densest, loosest);
}

double DemSimulator::realisationPorosity(double porosity, double pressure_Pa, uint32_t seed) {
  return porosityOf(realisationPacking(porosity, pressure_Pa, seed));
}

const GrainState& DemSimulator::realisationPacking(double porosity, double pressure_Pa,
                                                   uint32_t seed) {
  if (!(o_.porosityTolerance > 0))
    return packing(pressure_Pa, compactionFriction(porosity, pressure_Pa), seed);
  const auto [lo, hi] = porosityReach(pressure_Pa);
  const double target = std::clamp(porosity, lo, hi);
  // Compacted looser than the target, then densified by the friction ramp down to it: a seed
  // packs +-0.015 about the curve at one compaction friction, and its porosity is not smooth in
  // that friction (60 spheres at 100 kPa: 0.37 at 0, then 0.39-0.42 from 0.1 to 0.7 within
  // +-0.01), so a search over compaction frictions (6 packings) still missed by up to 0.009.
  // The ramp lowers the porosity monotonically and stops at the target in one packing.
  const double looser = compactionFriction(target + kSeedPorosityScatter, pressure_Pa);
  const std::size_t runsBefore = runs_;  // packing() counts a run when it packs
  const GrainState& g = packing(pressure_Pa, looser, seed, target);
  const bool packedNow = runs_ != runsBefore;
  if (packedNow && progress_ && std::abs(porosityOf(g) - target) > o_.porosityTolerance)
    *progress_ << "diagnose: seed " << seed << " packs porosity " << porosityOf(g) << " for "
               << target << " at " << pressure_Pa << " Pa (compaction friction " << looser
               << " packs it denser than the target)\n";
  return g;
}

TriaxialCurves DemSimulator::operator()(const ModelSettings& model, const TestCondition& given,
                                        uint32_t seed) {
  if (!model.shape.empty() && model.shape != o_.shape) {
    // particle_shape puts generic irregular grains in place of spheres; in place of the sand's
    // own shape it would test nothing the user asked.
    if (isTheSandsGrains(o_.shape))
      throw UnsupportedModel("DEM simulator: the grains are already the sand's (" + o_.shape +
                             ": " + o_.grainSource + "); a model of " + model.shape +
                             " grains does not apply");
    ModelSettings own = model;
    own.shape.clear();
    return ofShape(model.shape)(own, given, seed);
  }
  // Measured cell pressures scatter by a percent about their nominal value (TMD7 101.6 kPa,
  // TMD12 101.0 kPa): simulated at two significant digits, so tests share packings (a diagnosis
  // first gives tests within 10 % one pressure: shareCellPressures).
  TestCondition test = given;
  const double decade = std::pow(10.0, std::floor(std::log10(test.cellPressure_Pa)) - 1);
  test.cellPressure_Pa = std::round(test.cellPressure_Pa / decade) * decade;
  const bool byRelativeDensity = o_.maxVoidRatio > o_.minVoidRatio;
  if (model.form == "periodic") {
    warnOfSmallCell(test.maxAxialStrain);
    if (byRelativeDensity)
      test.porosity0 = matched_[test.id] = simulatedPorosity(test.porosity0, test.cellPressure_Pa);
    const auto [lo, hi] = porosityReach(test.cellPressure_Pa);
    if (test.porosity0 < lo || test.porosity0 > hi)
      clamped_[test.id] = std::clamp(test.porosity0, lo, hi);
    const GrainState& start = realisationPacking(test.porosity0, test.cellPressure_Pa, seed);
    PeriodicTriaxialResult run =
        periodic(model.contact, test.cellPressure_Pa, start, test.maxAxialStrain, seed);
    TriaxialCurves curves = curvesOf(run.points);
    curves.grainRotation_rad = std::move(run.grainRotation_rad);
    return curves;
  }
  if (model.form != "rigid" && model.form != "membrane")
    throw UnsupportedModel("DEM simulator: unknown form " + model.form);
  // The cylinder on its own porosity curve: at the periodic cell's compaction friction it packed
  // 0.04-0.06 looser than its test (and a Karlsruhe diagnosis named platen_rotation for it:
  // the looser cylinders contracted as the loose sand did where the denser periodic cells
  // dilated). Each realisation finds its own friction (cylinderFriction).
  test.porosity0 = cylinderPorosity(test.porosity0, test.cellPressure_Pa);
  if (byRelativeDensity) cylinderMatched_[test.id] = test.porosity0;
  const std::vector<double> curve = cylinderPorosityCurve(test.cellPressure_Pa);
  const auto [lo, hi] = std::minmax_element(curve.begin(), curve.end());
  if (test.porosity0 < *lo || test.porosity0 > *hi)
    cylinderClamped_[test.id] = std::clamp(test.porosity0, *lo, *hi);
  // cylinderFriction returns a friction whose packing it has (an old one packed again).
  const double friction = cylinderFriction(test.porosity0, test.cellPressure_Pa, seed);
  const GrainState& packed = cylinderPacking(test.cellPressure_Pa, friction, seed);
  std::map<std::string, AvatarPtr> avatars;
  for (std::size_t k = 0; k < cylinderLibrary_.size(); ++k)
    avatars["a" + std::to_string(k)] = cylinderLibrary_[k];
  const TriaxialConfig c =
      cylinderConfig(model, test.cellPressure_Pa, friction, test.maxAxialStrain, seed);
  TriaxialRun run(c, bodiesFromState(packed, avatars));
  ++runs_;
  std::vector<double> rotations;
  TriaxialCurves curves = curvesOf(runTriaxialCurves(run, c.axialStrain, 50, nullptr, &rotations));
  curves.grainRotation_rad = std::move(rotations);
  // The membrane's final radius profile (rigid walls keep the radius uniform: none given).
  if (const MembraneTriaxial* m = run.membrane())
    for (const Eigen::Vector2d& ring : m->membrane().radiusProfile_m(m->simulation().bodies())) {
      curves.finalRadius.height_m.push_back(ring.x());
      curves.finalRadius.radius_m.push_back(ring.y());
    }
  return curves;
}

TriaxialConfig DemSimulator::cylinderConfig(const ModelSettings& model, double pressure_Pa,
                                            double friction, double axialStrain,
                                            uint32_t seed) const {
  TriaxialConfig c;
  c.form = model.form;
  c.shape = o_.shape;
  c.shapes = o_.shapes;
  c.d50_m = o_.d50_m;
  c.voxelsPerDiameter = o_.voxelsPerDiameter;
  c.density_kg_m3 = o_.density_kg_m3;
  c.axialStrain = axialStrain;
  c.triaxial.grains = o_.cylinderGrains;
  c.triaxial.grainsAcross = 7;
  c.triaxial.axialStrainRate_1_s = o_.cylinderStrainRate_1_s;
  c.triaxial.cellPressure_Pa = pressure_Pa;
  c.triaxial.contact = model.contact;
  c.triaxial.compactionFriction = friction;
  c.triaxial.seed = seed;
  c.triaxial.mode = contactModeOf(o_);
  c.membrane.platenTilts = model.platenTilts;
  return c;
}

const GrainState& DemSimulator::cylinderPacking(double pressure_Pa, double friction,
                                                uint32_t seed) {
  const auto key = std::make_tuple(pressure_Pa, std::lround(friction * 1000), seed);
  const auto known = cylinderPackings_.find(key);
  if (known != cylinderPackings_.end()) return known->second;
  // The reference contact law of the periodic packings (see packing()), in the rigid form.
  RigidTriaxial specimen(cylinderLibrary_,
                         cylinderConfig({}, pressure_Pa, friction, 0.0, seed).triaxial);
  bool reached = false;
  specimen.compactIsotropically(kIsotropicTolerance, kIsotropicCalmSteps, kMaxIsotropicSteps,
                                reached);
  if (!reached)
    throw std::runtime_error("DEM simulator: the cylinder did not reach " +
                             std::to_string(pressure_Pa) + " Pa isotropically in " +
                             std::to_string(kMaxIsotropicSteps) + " steps");
  GrainState g;
  for (const Body& b : specimen.simulation().bodies()) {
    if (b.group != 0) continue;
    const auto at = std::find(cylinderLibrary_.begin(), cylinderLibrary_.end(), b.avatar);
    if (at == cylinderLibrary_.end())
      throw std::logic_error("DEM simulator: a cylinder grain of another library");
    g.grains.push_back(
        {"a" + std::to_string(at - cylinderLibrary_.begin()), b.position_m, b.orientation});
  }
  ++runs_;
  cylinderPorosities_[key] = specimen.porosity();
  if (progress_)
    *progress_ << "diagnose: the cylinder (seed " << seed << ") packs porosity "
               << specimen.porosity() << " at compaction friction " << friction << ", "
               << pressure_Pa << " Pa\n";
  return cylinderPackings_[key] = std::move(g);
}

namespace {

double number(const std::string& text, const std::string& key) {
  double x = 0.0;
  if (!parseExact(text, x))
    throw std::runtime_error("DEM simulator state " + key + ": \"" + text + "\" is not a number");
  return x;
}

std::vector<std::string> fields(const std::string& key) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t at; (at = key.find('@', begin)) != std::string::npos; begin = at + 1)
    out.push_back(key.substr(begin, at - begin));
  out.push_back(key.substr(begin));
  return out;
}

// A packing as numbers: the periodic cell (3; zeros without one), then per grain its library
// index (the avatars are named a0, a1, ...), position (3) and quaternion w x y z.
std::vector<double> placementValues(const GrainState& packing) {
  std::vector<double> v;
  for (int a = 0; a < 3; ++a)
    v.push_back(packing.periodicCell_m ? (*packing.periodicCell_m)[a] : 0.0);
  for (const GrainPlacement& g : packing.grains) {
    if (g.avatarId.size() < 2 || g.avatarId[0] != 'a')
      throw std::logic_error("DEM simulator: a packing grain of avatar " + g.avatarId);
    v.push_back(double(std::stoul(g.avatarId.substr(1))));
    v.insert(v.end(), {g.position_m.x(), g.position_m.y(), g.position_m.z(), g.orientation.w(),
                       g.orientation.x(), g.orientation.y(), g.orientation.z()});
  }
  return v;
}

// placementValues read back (no periodic cell set), indices checked against `librarySize`.
GrainState placementsOf(const std::vector<double>& v, std::size_t librarySize,
                        const std::string& key) {
  if (v.size() < 3 || (v.size() - 3) % 8 != 0)
    throw std::runtime_error("DEM simulator state " + key + " (" + std::to_string(v.size()) +
                             " values): not a packing");
  GrainState g;
  for (std::size_t at = 3; at < v.size(); at += 8) {
    if (!(v[at] >= 0 && v[at] < double(librarySize)))
      throw std::runtime_error("DEM simulator state " + key + ": avatar index out of range");
    GrainPlacement p;
    p.avatarId = "a" + std::to_string(std::size_t(v[at]));
    p.position_m = Eigen::Vector3d(v[at + 1], v[at + 2], v[at + 3]);
    p.orientation = Eigen::Quaterniond(v[at + 4], v[at + 5], v[at + 6], v[at + 7]);
    g.grains.push_back(p);
  }
  return g;
}

}  // namespace

ContactMode contactModeOf(const DemSimulatorOptions& o) {
  if (o.contactMode) return *o.contactMode;
  return isTheSandsGrains(o.shape) ? ContactMode::PerNode : ContactMode::PerPair;
}

std::string describe(const DemSimulatorOptions& o) {
  // "packing 2": packings with the reference contact law, seeds that place the avatars.
  std::string s = "packing 2 grains " + std::to_string(o.grains) + " cylinder_grains " +
                  std::to_string(o.cylinderGrains) + " shape " + o.shape + " shapes " +
                  std::to_string(o.shapes) + " d50_m " + exactText(o.d50_m) +
                  " voxels_per_diameter " + exactText(o.voxelsPerDiameter) + " density_kg_m3 " +
                  exactText(o.density_kg_m3) + " strain_rate_1_s " +
                  exactText(o.axialStrainRate_1_s) + " friction_steps";
  for (double f : o.frictionSteps) s += " " + exactText(f);
  // Options added later: written only where they differ from their defaults, so checkpoints
  // written before them stay valid.
  const DemSimulatorOptions defaults;
  if (o.resettleSteps != defaults.resettleSteps)
    s += " resettle_steps " + std::to_string(o.resettleSteps);
  if (o.maxServoRate_1_s != defaults.maxServoRate_1_s)
    s += " servo_rate_1_s " + exactText(o.maxServoRate_1_s);
  if (o.maxIsotropicSteps != defaults.maxIsotropicSteps)
    s += " isotropic_steps " + std::to_string(o.maxIsotropicSteps);
  // Written whenever on: checkpoints from before the per-realisation friction ramp hold
  // runs at the curve's friction or from the earlier search over compaction frictions
  // ("porosity_tolerance ... porosity_packings ..."), which are not the runs of this simulator.
  if (o.porosityTolerance > 0) s += " porosity_ramp " + exactText(o.porosityTolerance);
  // Cylinders ran at the triaxial config's 5 /s before this option: a checkpoint without it
  // holds such runs.
  if (o.cylinderStrainRate_1_s != 5.0)
    s += " cylinder_strain_rate_1_s " + exactText(o.cylinderStrainRate_1_s);
  // Cylinders re-settled from a packing kept per (pressure, friction, seed), not compressed
  // from the lattice under each model's law.
  s += " cylinder_packings 1";
  // Densities matched by relative density: other porosities than a checkpoint without it.
  if (o.maxVoidRatio > o.minVoidRatio)
    s += " void_ratio_range " + exactText(o.minVoidRatio) + " " + exactText(o.maxVoidRatio);
  // Irregular grains graded as the spheres are (before: all of D50).
  if (o.shape == "irregular") s += " graded 1";
  if (isTheSandsGrains(o.shape))
    s += " grain_source " + grainSourceFingerprint({o.shape, o.grainSource});
  // Grains other than spheres step at the critical step of their turning radius
  // (Avatar::turningRadius_vox), longer than the bounding radius's before it: other runs.
  if (o.shape != "sphere") s += " time_step turning_radius";
  // Per pair (all runs before the option): not written.
  if (contactModeOf(o) == ContactMode::PerNode) s += " contact per_node";
  return s;
}

std::map<std::string, std::vector<double>> DemSimulator::state() const {
  std::map<std::string, std::vector<double>> out;
  for (const auto& [pressure, curve] : porosityCurves_)
    out["porosity_curve@" + exactText(pressure)] = curve;
  for (const auto& [id, porosity] : clamped_) out["clamped@" + id] = {porosity};
  for (const auto& [id, porosity] : matched_) out["matched@" + id] = {porosity};
  for (const auto& [key, packing] : packings_) {
    // A ramped packing's key adds its target porosity (unramped keys are as before it).
    const double target = std::get<3>(key);
    out["packing@" + exactText(std::get<0>(key)) + "@" + std::to_string(std::get<1>(key)) + "@" +
        std::to_string(std::get<2>(key)) + (target > 0 ? "@" + exactText(target) : "")] =
        placementValues(packing);
  }
  for (const auto& [key, packing] : cylinderPackings_)
    out["shuffled_cylinder_packing@" + exactText(std::get<0>(key)) + "@" +
        std::to_string(std::get<1>(key)) + "@" + std::to_string(std::get<2>(key))] =
        placementValues(packing);
  for (const auto& [key, porosity] : cylinderPorosities_)
    out["shuffled_cylinder_porosity@" + exactText(std::get<0>(key)) + "@" +
        std::to_string(std::get<1>(key)) + "@" + std::to_string(std::get<2>(key))] = {porosity};
  for (const auto& [id, porosity] : cylinderMatched_) out["cylinder_matched@" + id] = {porosity};
  for (const auto& [id, porosity] : cylinderClamped_) out["cylinder_clamped@" + id] = {porosity};
  for (const auto& [shape, simulator] : otherShapes_)
    for (auto& [key, values] : simulator->state()) out["shape@" + shape + "@" + key] = values;
  return out;
}

void DemSimulator::restoreState(const std::map<std::string, std::vector<double>>& state) {
  std::map<std::string, std::map<std::string, std::vector<double>>> ofShapes;
  for (const auto& [key, v] : state) try {
      const std::vector<std::string> f = fields(key);
      if (f[0] == "shape" && f.size() > 2 && f[1] != o_.shape) {
        ofShapes[f[1]][key.substr(f[0].size() + f[1].size() + 2)] = v;
      } else if (f[0] == "porosity_curve" && f.size() == 2 && v.size() == o_.frictionSteps.size()) {
        porosityCurves_[number(f[1], key)] = v;
      } else if (f[0] == "clamped" && f.size() == 2 && v.size() == 1) {
        clamped_[f[1]] = v[0];
      } else if (f[0] == "matched" && f.size() == 2 && v.size() == 1) {
        matched_[f[1]] = v[0];
      } else if (f[0] == "packing" && (f.size() == 4 || f.size() == 5)) {
        GrainState g = placementsOf(v, library_.size(), key);
        g.periodicCell_m = Eigen::Vector3d(v[0], v[1], v[2]);
        packings_[std::make_tuple(number(f[1], key), std::stol(f[2]), uint32_t(std::stoul(f[3])),
                                  f.size() == 5 ? number(f[4], key) : 0.0)] = g;
      } else if (f[0] == "cylinder_packing" || f[0] == "cylinder_porosity") {
        // Cylinders of before the sizes were shuffled over the lattice sites by the seed
        // (rigid_triaxial.cpp, 2026-12-21): their realisations differed in orientation only.
        // Dropped: the records of runs on them are not replayed either (";cylinder=shuffled").
      } else if (f[0] == "shuffled_cylinder_porosity" && f.size() == 4 && v.size() == 1) {
        cylinderPorosities_[std::make_tuple(number(f[1], key), std::stol(f[2]),
                                            uint32_t(std::stoul(f[3])))] = v[0];
      } else if (f[0] == "cylinder_matched" && f.size() == 2 && v.size() == 1) {
        cylinderMatched_[f[1]] = v[0];
      } else if (f[0] == "cylinder_clamped" && f.size() == 2 && v.size() == 1) {
        cylinderClamped_[f[1]] = v[0];
      } else if (f[0] == "shuffled_cylinder_packing" && f.size() == 4) {
        cylinderPackings_[std::make_tuple(number(f[1], key), std::stol(f[2]),
                                          uint32_t(std::stoul(f[3])))] =
            placementsOf(v, cylinderLibrary_.size(), key);
      } else {
        throw std::runtime_error("DEM simulator state " + key + " (" + std::to_string(v.size()) +
                                 " values): not a state this simulator writes (other options?)");
      }
    } catch (const std::logic_error&) {  // std::stol and friends
      throw std::runtime_error("DEM simulator state " + key + ": unreadable");
    }
  for (const auto& [shape, values] : ofShapes) try {
      ofShape(shape).restoreState(values);
    } catch (const std::invalid_argument& e) {  // an unknown shape
      throw std::runtime_error("DEM simulator state shape@" + shape + ": " + e.what());
    }
}

TestSimulator asTestSimulator(const std::shared_ptr<DemSimulator>& simulator) {
  return [simulator](const ModelSettings& m, const TestCondition& t, uint32_t seed) {
    return (*simulator)(m, t, seed);
  };
}

}  // namespace avatar
