#include "avatar/dem/membrane_triaxial.h"

#include "avatar/vdb/avatar_builders.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace avatar {
namespace {

constexpr std::size_t kBottom = 0, kPlaten = 1;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

MembraneTriaxialOptions publishedMembraneOptions() {
  MembraneTriaxialOptions o;
  o.membraneContact.normalStiffness_N_m = 3e4;
  o.membraneContact.shearStiffness_N_m = 0.0;
  o.membraneContact.friction = 0.0;
  o.membraneContact.tangentialLaw = "none";
  o.platenContact.normalStiffness_N_m = 3e4;
  o.platenContact.shearStiffness_N_m = 2.7e4;
  o.platenContact.friction = 0.5;
  o.platen.radius_m = 0.0;
  o.platen.height_m = 0.0;
  return o;
}

MembraneTriaxial::MembraneTriaxial(const RigidTriaxial& prepared, const RigidTriaxialOptions& rigid,
                                   const MembraneTriaxialOptions& options,
                                   const MembraneResume* resume)
    : rigid_(rigid), options_(options), constants_(prepared.constants()) {
  const Simulation& before = prepared.simulation();
  const TriaxialState s = prepared.state();
  std::vector<Body> bodies = before.bodies();
  const SpecimenConstants& specimen = constants_;

  // The membrane fitted around the specimen: sphere surfaces on the rigid wall's radius.
  MembraneOptions m;
  m.sphereRadius_m =
      options_.sphereRadius_m > 0 ? options_.sphereRadius_m : specimen.meanDiameter_m * 0.22 / 0.34;
  m.radius_m = s.radius_m + m.sphereRadius_m;
  m.bottom_m = before.walls()[kBottom].point_m.z();
  m.top_m = before.walls()[kPlaten].point_m.z();
  // What keeps grains in is the gap a grain pressed between two spheres opens, about p r^2 / k
  // against the spheres' size r: the published 100 N/m for r = 0.22 mm at 100 kPa, scaled to
  // keep p r / k. (Scaling k with the specimen's radius instead, to keep the share of the
  // pressure the membrane's hoop stiffness carries, let 314 grain-checks escape in the 150-grain
  // test run to 15 %.)
  const double published = 100.0 * (m.sphereRadius_m / 0.22e-3) * (rigid_.cellPressure_Pa / 1e5);
  m.bondNormal_N_m = options_.bondNormal_N_m > 0 ? options_.bondNormal_N_m : published;
  m.bondShear_N_m = options_.bondShear_N_m > 0 ? options_.bondShear_N_m : published;
  m.nestingGrainDiameter_m = specimen.meanDiameter_m;
  m.density_kg_m3 = options_.membraneDensity_kg_m3;
  membrane_ = std::make_unique<Membrane>(m);
  AvatarOptions sphereOptions;
  sphereOptions.material.voxelSize_m = bodies[0].avatar->voxelSize_m();
  sphereOptions.material.density_kg_m3 = m.density_kg_m3;
  const AvatarPtr sphere =
      makeSphereAvatar(2 * m.sphereRadius_m / sphereOptions.material.voxelSize_m, sphereOptions);
  // The avatar's level-set diameter differs from the nominal one by a fraction of a voxel: use it.
  m.sphereRadius_m = 0.5 * sphere->equivalentDiameter_vox() * sphere->voxelSize_m();
  m.radius_m = s.radius_m + m.sphereRadius_m;
  if (resume) m = resume->membrane;
  membrane_ = std::make_unique<Membrane>(m);
  // Fewer spheres around and the polygon of centres is no cylinder (9 around: the enclosed volume
  // is 12 % short) and grains slip between them.
  if (membrane_->perRing() < 12)
    throw std::invalid_argument("membrane: only " + std::to_string(membrane_->perRing()) +
                                " spheres around a specimen of "
                                "radius " +
                                std::to_string(s.radius_m) +
                                " m; at least 12 are needed: a wider specimen "
                                "(grains_across) or a smaller membrane_sphere_radius_m");
  std::vector<Body> spheres = membrane_->makeBodies(sphere, bodies.size());
  bodies.insert(bodies.end(), spheres.begin(), spheres.end());
  for (int k = 0; k < membrane_->perRing(); ++k)
    topRow_.push_back(membrane_->body(membrane_->rings() - 1, k));

  TiltingPlatenOptions p = options_.platen;
  if (!(p.radius_m > 0)) p.radius_m = s.radius_m * 7.5 / 5.0;
  if (!(p.height_m > 0)) p.height_m = s.radius_m * 11.4 / 5.0;
  if (resume) p = resume->platen;
  platen_ = std::make_unique<TiltingPlaten>(
      p, resume ? resume->platenStartFace_m : before.walls()[kPlaten].point_m,
      -Eigen::Vector3d::UnitZ());
  if (resume) {
    platen_->restore(resume->platenState);
    h0_m_ = resume->h0_m;
    v0_m3_ = resume->v0_m3;
  }

  SimulationOptions so = before.options();
  so.contact = rigid_.contact;
  so.boundaryContact = {options_.membraneContact};
  so.timeStep_s = 1.0;
  sim_ = std::make_unique<Simulation>(bodies, so);
  sim_->addWall(planeWall(Eigen::Vector3d(0, 0, m.bottom_m), Eigen::Vector3d::UnitZ(),
                          options_.platenContact, "bottom"));
  sim_->addWall(platen_->faceWall(options_.platenContact));
  sim_->setTimeStep(std::min(before.options().timeStep_s, sim_->criticalTimeStep_s()));
  sim_->setExternalForces([this](const Simulation& sim, std::vector<Eigen::Vector3d>& force) {
    membrane_->addForces(sim.bodies(), rigid_.cellPressure_Pa, force);
  });
}

MembraneResume MembraneTriaxial::resumeState() const {
  MembraneResume r;
  r.membrane = membrane_->options();
  r.platen = platen_->options();
  r.platenStartFace_m = platen_->startFace_m();
  r.platenState = platen_->state();
  r.h0_m = h0_m_;
  r.v0_m3 = v0_m3_;
  return r;
}

TriaxialState MembraneTriaxial::state() const {
  TriaxialState s;
  s.height_m =
      (platen_->faceCentre_m() - sim_->walls()[kBottom].point_m).dot(Eigen::Vector3d::UnitZ());
  s.volume_m3 = membrane_->enclosedVolume_m3(sim_->bodies());
  const double area = s.volume_m3 / s.height_m;
  s.radius_m = std::sqrt(area / kPi);
  s.sigma1_Pa = sim_->wallNormalForce_N(kPlaten) / area;
  s.sigma3_Pa = rigid_.cellPressure_Pa;  // what the cell applies (point() has the specimen's)
  return s;
}

void MembraneTriaxial::step(const Eigen::Vector3d& ramVelocity) {
  const double dt = sim_->options().timeStep_s;
  platen_->setRamVelocity(ramVelocity);
  platen_->updateWall(sim_->walls()[kPlaten]);
  std::vector<Body>& bodies = sim_->bodies();
  for (std::size_t i : topRow_) bodies[i].velocity_m_s = platen_->velocityOf(bodies[i].position_m);
  sim_->step();
  // The platen turns under the grains on its face and the membrane row fixed to it.
  Eigen::Vector3d force = sim_->wallForce_N(kPlaten);
  Eigen::Vector3d moment = sim_->wallMoment_Nm(kPlaten);
  const Eigen::Vector3d face = sim_->walls()[kPlaten].point_m;
  for (std::size_t i : topRow_) {
    force += sim_->force_N(i);
    moment += (bodies[i].position_m - face).cross(sim_->force_N(i));
  }
  if (options_.platenTilts)
    platen_->advance(force, moment, dt);
  else
    platen_->advance(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), dt);
  platen_->updateWall(sim_->walls()[kPlaten]);
  const std::vector<Eigen::Vector3d>& reference = membrane_->referencePositions_m();
  for (std::size_t i : topRow_) {
    bodies[i].position_m = platen_->carried_m(reference[i - membrane_->firstBody()]);
    bodies[i].velocity_m_s = platen_->velocityOf(bodies[i].position_m);
  }
}

void MembraneTriaxial::stepIsotropic() {
  step(Eigen::Vector3d(0, 0, -servoSpeed_m_s(rigid_, state().sigma1_Pa)));
}

std::size_t MembraneTriaxial::compactIsotropically(double tolerance, std::size_t calmSteps,
                                                   std::size_t maxSteps, bool& reached,
                                                   std::ostream* progress) {
  StressWindow window(calmSteps, tolerance);
  std::size_t steps = 0;
  reached = false;
  while (!reached && steps < maxSteps) {
    stepIsotropic();
    ++steps;
    const TriaxialState s = state();
    reached = window.add(s.sigma1_Pa / rigid_.cellPressure_Pa - 1, 0.0);
    if (progress && steps % 5000 == 0)
      *progress << "isotropic (membrane): step " << steps << "  sigma1 " << s.sigma1_Pa
                << " Pa  radius " << s.radius_m << " m\n";
  }
  return steps;
}

void MembraneTriaxial::stepAxial() {
  step(Eigen::Vector3d(0, 0, -rigid_.axialStrainRate_1_s * state().height_m));
}

void MembraneTriaxial::startLoading() {
  const TriaxialState s = state();
  h0_m_ = s.height_m;
  v0_m3_ = s.volume_m3;
}

TriaxialPoint MembraneTriaxial::point() const {
  if (!(h0_m_ > 0.0)) throw std::logic_error("triaxial: call startLoading() before point()");
  TriaxialState s = state();
  const double platen = s.sigma1_Pa;
  const SpecimenStress specimen = specimenStress_Pa();
  s.sigma1_Pa = specimen.axial_Pa;
  s.sigma3_Pa = specimen.radial_Pa;
  TriaxialPoint p = curvePoint(s, h0_m_, v0_m3_, constants_, sim_->statistics().touchingPairs,
                               rigid_.axialStrainRate_1_s);
  p.cellPressure_Pa = rigid_.cellPressure_Pa;
  p.platenStress_Pa = platen;
  p.platenTilt_rad = platen_->tilt_rad();
  p.platenLateral_m = platen_->lateralDisplacement_m().norm();
  return p;
}

MembraneTriaxial::SpecimenStress MembraneTriaxial::specimenStress_Pa() const {
  // The boundary's side of sigma V = sum F (x) d: -sum f (x) x over the contacts of grains with
  // the platens and the membrane (f on the grain, x the contact point from the specimen's
  // centre). Axially -sum f_z z, radially -sum f . rho / 2 (rho from the axis).
  const std::size_t first = membrane_->firstBody(), last = first + membrane_->spheres();
  auto isBoundary = [&](int64_t body) {
    return body < 0 || (body >= int64_t(first) && body < int64_t(last));
  };
  Eigen::Vector3d centre = membrane_->options().axisPoint_m;
  centre.z() = 0.5 * (sim_->walls()[kBottom].point_m.z() + platen_->faceCentre_m().z());
  double axial = 0.0, radial = 0.0;
  for (const ContactOutput& c : sim_->contacts()) {
    const bool aBoundary = isBoundary(c.a), bBoundary = isBoundary(c.b);
    if (aBoundary == bBoundary) continue;
    const Eigen::Vector3d x = c.point_m - centre;
    const Eigen::Vector3d onGrain = aBoundary ? Eigen::Vector3d(-c.force_N) : c.force_N;
    axial -= onGrain.z() * x.z();
    radial -= 0.5 * (onGrain.x() * x.x() + onGrain.y() * x.y());
  }
  const double volume = state().volume_m3;
  return {axial / volume, radial / volume};
}

std::size_t MembraneTriaxial::escapedGrains() const {
  const std::vector<Body>& bodies = sim_->bodies();
  const Eigen::Vector3d axis = membrane_->options().axisPoint_m;
  const double bottom = sim_->walls()[kBottom].point_m.z();
  const Eigen::Vector3d face = platen_->faceCentre_m(), normal = platen_->faceNormal();
  const int rings = membrane_->rings(), n = membrane_->perRing();
  std::size_t escaped = 0;
  for (std::size_t g = 0; g < constants_.grains; ++g) {
    const Eigen::Vector3d& x = bodies[g].position_m;
    if (x.z() < bottom || (x - face).dot(normal) < 0) {
      ++escaped;
      continue;
    }
    const Eigen::Vector2d r(x.x() - axis.x(), x.y() - axis.y());
    double angle = std::atan2(r.y(), r.x());
    if (angle < 0) angle += 2 * kPi;
    // The membrane spheres nearest in angle on the rings around the grain's height: the grain is
    // out if it is farther from the axis than all of them.
    double outer = 0.0;
    for (int ring = 0; ring < rings; ++ring) {
      const double z = bodies[membrane_->body(ring, 0)].position_m.z();
      if (std::abs(z - x.z()) > 2 * membrane_->options().sphereRadius_m + constants_.meanDiameter_m)
        continue;
      const int k = static_cast<int>(std::lround(angle / (2 * kPi) * n - 0.5 * (ring % 2))) % n;
      for (int dk = -1; dk <= 1; ++dk) {
        const Eigen::Vector3d s = bodies[membrane_->body(ring, (k + dk + n) % n)].position_m - axis;
        outer = std::max(outer, std::hypot(s.x(), s.y()));
      }
    }
    if (r.norm() > outer) ++escaped;
  }
  return escaped;
}

}  // namespace avatar
