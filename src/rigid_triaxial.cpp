#include "avatar/dem/rigid_triaxial.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <random>
#include <stdexcept>

namespace avatar {
namespace {

constexpr std::size_t kBottom = 0, kTop = 1, kCylinder = 2;

}  // namespace

bool StressWindow::add(double error1, double error3) {
  sum1_ += error1;
  sum3_ += error3;
  worst_ = std::max({worst_, std::abs(error1), std::abs(error3)});
  if (++n_ < steps_) return false;
  const bool settled = std::abs(sum1_ / double(n_)) < tolerance_ &&
                       std::abs(sum3_ / double(n_)) < tolerance_ && worst_ < 3 * tolerance_;
  sum1_ = sum3_ = worst_ = 0.0;
  n_ = 0;
  return settled;
}

namespace {

Simulation makeSpecimen(const std::vector<AvatarPtr>& library, const RigidTriaxialOptions& o) {
  if (library.empty()) throw std::invalid_argument("triaxial: empty avatar library");
  if (!(o.cellPressure_Pa > 0.0))
    throw std::invalid_argument("triaxial: cell pressure must be positive (Pa)");
  // Lattice spacing: twice the largest node extent plus half a voxel, so that no two grains
  // overlap in any orientation and the specimen starts not far from dense.
  double rMax = 0.0;
  for (const AvatarPtr& a : library)
    rMax = std::max(rMax, (a->nodeExtent_vox() + 0.5) * a->voxelSize_m());
  const double spacing = 2.0 * rMax;
  const double radius = 0.5 * spacing * double(o.grainsAcross);
  std::mt19937 rng(o.seed);
  // Lattice sites inside the cylinder, layer by layer.
  std::vector<Eigen::Vector3d> sites;
  const int across = int(o.grainsAcross);
  for (int k = 0; sites.size() < o.grains; ++k)
    for (int j = 0; j < across && sites.size() < o.grains; ++j)
      for (int i = 0; i < across && sites.size() < o.grains; ++i) {
        const Eigen::Vector3d p((i + 0.5) * spacing - radius, (j + 0.5) * spacing - radius,
                                (k + 0.5) * spacing);
        if (std::hypot(p.x(), p.y()) <= radius - 0.5 * spacing) sites.push_back(p);
      }
  // The library's avatars shuffled over the sites by the seed (as the periodic packing does):
  // assigned in site order, realisations differed only in orientation, which does not change a
  // sphere, and frictionless cylinders of seeds 1 and 2 packed to the same porosity to the bit.
  std::vector<std::size_t> which(sites.size());
  for (std::size_t n = 0; n < which.size(); ++n) which[n] = n % library.size();
  std::shuffle(which.begin(), which.end(), rng);
  std::vector<Body> bodies;
  for (std::size_t n = 0; n < sites.size(); ++n)
    bodies.push_back(makeBody(library[which[n]], sites[n], randomOrientation(rng)));
  double top = 0.0;
  for (const Body& b : bodies) top = std::max(top, b.position_m.z() + 0.5 * spacing);
  return specimenInside(std::move(bodies), o, 0.0, top, radius);
}

}  // namespace

Simulation specimenInside(std::vector<Body> bodies, const RigidTriaxialOptions& o, double bottom_m,
                          double top_m, double radius_m) {
  const double top = top_m, radius = radius_m;
  SimulationOptions so;
  so.contact = o.contact;
  so.narrowPhase.mode = o.mode;
  so.narrowPhase.analyticSpheres = o.analyticSpheres;
  so.damping = {Damping::Kind::NonViscous, o.damping};
  so.timeStep_s = 1.0;  // replaced by the critical estimate below (checked at the first step)
  Simulation sim(bodies, so);
  ContactParameters wall = o.contact;
  wall.friction = 0.0;  // frictionless platens and wall (the rigid form)
  sim.addWall(planeWall(Eigen::Vector3d(0, 0, bottom_m), Eigen::Vector3d::UnitZ(), wall, "bottom"));
  sim.addWall(planeWall(Eigen::Vector3d(0, 0, top), -Eigen::Vector3d::UnitZ(), wall, "top"));
  sim.addWall(
      cylinderWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), radius, wall, "cylinder"));
  sim.setTimeStep(sim.criticalTimeStep_s());
  return sim;
}

namespace {

// Given grains: the walls just clear of them, on the axis through their mean x, y... the axis is
// the z axis here, so the grains are first centred on it.
Simulation givenSpecimen(std::vector<Body> bodies, const RigidTriaxialOptions& o) {
  if (bodies.empty()) throw std::invalid_argument("triaxial: no grains given");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Body& b : bodies) mean += b.position_m;
  mean /= double(bodies.size());
  double bottom = 1e300, top = -1e300, radius = 0.0;
  for (Body& b : bodies) {
    b.position_m -= Eigen::Vector3d(mean.x(), mean.y(), 0.0);
    const double extent = (b.avatar->nodeExtent_vox() + 0.5) * b.avatar->voxelSize_m();
    bottom = std::min(bottom, b.position_m.z() - extent);
    top = std::max(top, b.position_m.z() + extent);
    radius = std::max(radius, std::hypot(b.position_m.x(), b.position_m.y()) + extent);
  }
  return specimenInside(std::move(bodies), o, bottom, top, radius);
}

}  // namespace

RigidTriaxial::RigidTriaxial(const std::vector<AvatarPtr>& library,
                             const RigidTriaxialOptions& options)
    : RigidTriaxial(makeSpecimen(library, options), options) {}

RigidTriaxial::RigidTriaxial(std::vector<Body> grains, const RigidTriaxialOptions& options)
    : RigidTriaxial(givenSpecimen(std::move(grains), options), options) {}

RigidTriaxial::RigidTriaxial(Simulation specimen, const RigidTriaxialOptions& options)
    : options_(options), sim_(std::move(specimen)) {
  if (options_.compactionFriction >= 0.0) {
    ContactParameters compaction = options_.contact;
    compaction.friction = options_.compactionFriction;
    sim_.setContactParameters(compaction);
  }
  constants_ = specimenConstants(sim_.bodies());
}

SpecimenConstants specimenConstants(const std::vector<Body>& bodies) {
  SpecimenConstants c;
  for (const Body& b : bodies) {
    if (b.group != 0) continue;
    ++c.grains;
    c.solid_m3 += b.avatar->volume_m3();
    c.meanDiameter_m += b.avatar->equivalentDiameter_vox() * b.avatar->voxelSize_m();
    c.meanDensity_kg_m3 += b.mass_kg / b.avatar->volume_m3();
  }
  c.meanDiameter_m /= double(c.grains);
  c.meanDensity_kg_m3 /= double(c.grains);
  return c;
}

TriaxialPoint curvePoint(const TriaxialState& s, double h0_m, double v0_m3,
                         const SpecimenConstants& specimen, std::size_t touchingPairs,
                         double axialStrainRate_1_s) {
  TriaxialPoint p;
  p.axialStrain = 1.0 - s.height_m / h0_m;
  p.volumetricStrain = (s.volume_m3 - v0_m3) / v0_m3;
  p.sigma1_Pa = s.sigma1_Pa;
  p.sigma3_Pa = s.sigma3_Pa;
  p.stressRatio = s.sigma3_Pa > 0.0 ? s.sigma1_Pa / s.sigma3_Pa : 0.0;
  p.q_Pa = s.sigma1_Pa - s.sigma3_Pa;
  p.p_Pa = (s.sigma1_Pa + 2.0 * s.sigma3_Pa) / 3.0;
  p.porosity = 1.0 - specimen.solid_m3 / s.volume_m3;
  p.coordination = 2.0 * double(touchingPairs) / double(specimen.grains);
  p.inertialNumber = p.p_Pa > 0.0 ? axialStrainRate_1_s * specimen.meanDiameter_m *
                                        std::sqrt(specimen.meanDensity_kg_m3 / p.p_Pa)
                                  : 0.0;
  return p;
}

double servoSpeed_m_s(const RigidTriaxialOptions& o, double sigma) {
  const double e = (o.cellPressure_Pa - sigma) / o.cellPressure_Pa;
  return std::clamp(o.servoGain * e, -1.0, 1.0) * o.maxWallSpeed_m_s;
}

TriaxialState RigidTriaxial::state() const {
  TriaxialState s;
  s.height_m = sim_.walls()[kTop].point_m.z() - sim_.walls()[kBottom].point_m.z();
  s.radius_m = sim_.walls()[kCylinder].radius_m;
  s.sigma1_Pa = sim_.wallNormalForce_N(kTop) / (M_PI * s.radius_m * s.radius_m);
  s.sigma3_Pa = sim_.wallNormalForce_N(kCylinder) / (2.0 * M_PI * s.radius_m * s.height_m);
  s.volume_m3 = M_PI * s.radius_m * s.radius_m * s.height_m;
  return s;
}

void RigidTriaxial::stepIsotropic() {
  sim_.step();
  const TriaxialState s = state();
  sim_.walls()[kTop].velocity_m_s = Eigen::Vector3d(0, 0, -servoSpeed_m_s(options_, s.sigma1_Pa));
  sim_.walls()[kCylinder].radialVelocity_m_s = -servoSpeed_m_s(options_, s.sigma3_Pa);
}

std::size_t RigidTriaxial::compactIsotropically(double tolerance, std::size_t calmSteps,
                                                std::size_t maxSteps, bool& reached,
                                                std::ostream* progress) {
  const double p0 = options_.cellPressure_Pa;
  StressWindow window(calmSteps, tolerance);
  std::size_t steps = 0;
  reached = false;
  while (!reached && steps < maxSteps) {
    stepIsotropic();
    ++steps;
    const TriaxialState s = state();
    reached = window.add(s.sigma1_Pa / p0 - 1, s.sigma3_Pa / p0 - 1);
    if (progress && steps % 5000 == 0)
      *progress << "isotropic: step " << steps << "  sigma1 " << s.sigma1_Pa << " Pa  sigma3 "
                << s.sigma3_Pa << " Pa\n";
  }
  return steps;
}

void RigidTriaxial::stepAxial() {
  sim_.step();
  const TriaxialState s = state();
  sim_.walls()[kTop].velocity_m_s =
      Eigen::Vector3d(0, 0, -options_.axialStrainRate_1_s * s.height_m);
  sim_.walls()[kCylinder].radialVelocity_m_s = -servoSpeed_m_s(options_, s.sigma3_Pa);
}

void RigidTriaxial::startLoading() {
  if (options_.compactionFriction >= 0.0) sim_.setContactParameters(options_.contact);
  const TriaxialState s = state();
  h0_m_ = s.height_m;
  v0_m3_ = s.volume_m3;
}

void RigidTriaxial::resumeLoading(double h0_m, double v0_m3) {
  if (options_.compactionFriction >= 0.0) sim_.setContactParameters(options_.contact);
  h0_m_ = h0_m;
  v0_m3_ = v0_m3;
}

TriaxialPoint RigidTriaxial::point() const {
  if (!(h0_m_ > 0.0)) throw std::logic_error("triaxial: call startLoading() before point()");
  TriaxialPoint p = curvePoint(state(), h0_m_, v0_m3_, constants_, sim_.statistics().touchingPairs,
                               options_.axialStrainRate_1_s);
  p.cellPressure_Pa = options_.cellPressure_Pa;
  p.platenStress_Pa = p.sigma1_Pa;
  return p;
}

std::unique_ptr<RigidTriaxial> compactToPorosity(const std::vector<AvatarPtr>& library,
                                                 RigidTriaxialOptions options, double porosity,
                                                 double tolerance, int maxTrials,
                                                 double& frictionUsed, std::ostream* progress) {
  auto trial = [&](double friction, double& reached) {
    options.compactionFriction = friction;
    auto specimen = std::make_unique<RigidTriaxial>(library, options);
    bool settled = false;
    specimen->compactIsotropically(0.01, 500, 400000, settled);
    if (!settled)
      throw std::runtime_error("target porosity: compaction with friction " +
                               std::to_string(friction) + " did not settle at the cell pressure");
    reached = specimen->porosity();
    if (progress)
      *progress << "target porosity " << porosity << ": compaction friction " << friction
                << " gives " << reached << "\n";
    return specimen;
  };
  double lo = 0.0, hi = 1.0, nLo = 0.0, nHi = 0.0;
  std::unique_ptr<RigidTriaxial> best = trial(lo, nLo);
  frictionUsed = lo;
  double bestError = std::abs(nLo - porosity);
  if (porosity < nLo - tolerance)
    throw std::runtime_error("target porosity " + std::to_string(porosity) +
                             " is impossible for this specimen: frictionless compaction packs it "
                             "to " +
                             std::to_string(nLo) + " at the densest");
  if (bestError <= tolerance) return best;
  std::unique_ptr<RigidTriaxial> loose = trial(hi, nHi);
  if (porosity > nHi + tolerance)
    throw std::runtime_error("target porosity " + std::to_string(porosity) +
                             " is impossible for this specimen: compaction with friction 1 packs "
                             "it to " +
                             std::to_string(nHi) + " at the loosest");
  if (std::abs(nHi - porosity) < bestError) {
    best = std::move(loose);
    frictionUsed = hi;
    bestError = std::abs(nHi - porosity);
  }
  for (int t = 2; t < maxTrials && bestError > tolerance; ++t) {
    // Interpolate in friction between the bracketing trials (porosity grows with friction),
    // kept away from the ends so a flat stretch still halves the bracket.
    const double f = std::clamp((porosity - nLo) / (nHi - nLo), 0.2, 0.8);
    const double mid = lo + f * (hi - lo);
    double n = 0.0;
    std::unique_ptr<RigidTriaxial> s = trial(mid, n);
    if (std::abs(n - porosity) < bestError) {
      best = std::move(s);
      frictionUsed = mid;
      bestError = std::abs(n - porosity);
    }
    (n < porosity ? lo : hi) = mid;
    (n < porosity ? nLo : nHi) = n;
  }
  return best;
}

}  // namespace avatar
