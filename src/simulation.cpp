#include "avatar/dem/simulation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace avatar {
namespace {

std::string format(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

}  // namespace

Simulation::Simulation(std::vector<Body> bodies, const SimulationOptions& options)
    : bodies_(std::move(bodies)), options_(options), model_(options.contact) {
  double rMax = 0.0;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    if (!b.avatar) throw std::invalid_argument("body " + std::to_string(i) + " has no avatar");
    if (!(b.mass_kg > 0.0) || !(b.inertia_kgm2.minCoeff() > 0.0))
      throw std::invalid_argument("body " + std::to_string(i) +
                                  " needs a positive mass and inertia (use makeBody)");
    rMax = std::max(rMax, b.avatar->boundingRadius_m());
  }
  if (!(options_.timeStep_s > 0.0) || !std::isfinite(options_.timeStep_s))
    throw std::invalid_argument("time step must be positive (s), got " +
                                format(options_.timeStep_s));
  broadPhase_.setSkin(options_.skin_m > 0.0 ? options_.skin_m : 0.2 * rMax);
  for (const ContactParameters& c : options_.boundaryContact) boundaryModels_.emplace_back(c);
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].group > boundaryModels_.size())
      throw std::invalid_argument("body " + std::to_string(i) + " is in group " +
                                  std::to_string(bodies_[i].group) + " but only " +
                                  std::to_string(boundaryModels_.size()) +
                                  " boundary contact laws are given");
  force_.assign(bodies_.size(), Eigen::Vector3d::Zero());
  torque_.assign(bodies_.size(), Eigen::Vector3d::Zero());
}

void Simulation::setContactParameters(const ContactParameters& contact) {
  model_ = ContactModel(contact);
  options_.contact = contact;
  timeStepChecked_ = false;
}

std::size_t Simulation::addWall(const Wall& wall) {
  wallModels_.emplace_back(wall.contact);
  walls_.push_back(wall);
  wallContacts_.emplace_back();
  wallForce_.push_back(Eigen::Vector3d::Zero());
  wallNormalForce_.push_back(0.0);
  wallMoment_.push_back(Eigen::Vector3d::Zero());
  return walls_.size() - 1;
}

void Simulation::setPeriodicCell(const PeriodicCell& cell) {
  if (cell.enabled && !(cell.size_m.minCoeff() > 0.0))
    throw std::invalid_argument("periodic cell: every side must be positive (m)");
  cell_ = cell;
  pairs_.clear();
  broadPhase_.restore({}, Eigen::Vector3d::Zero(), broadPhase_.builds());
}

double Simulation::criticalTimeStep_s() const {
  const bool perNode = options_.narrowPhase.mode == ContactMode::PerNode;
  const double springs = 12.0 * (perNode ? 2.0 : 1.0);
  double dt = std::numeric_limits<double>::infinity();
  std::size_t grains = 0;
  for (const Body& b : bodies_) grains += b.group == 0 ? 1 : 0;
  const bool boundaryBodies = grains < bodies_.size();
  for (const Body& b : bodies_) {
    if (b.fixed) continue;
    const double d = b.avatar->equivalentDiameter_vox() * b.avatar->voxelSize_m();
    // Only the springs a body can have: grain-grain where there is another grain, walls for
    // grains, boundary laws between grains and boundary bodies.
    double k = 0.0;
    if (b.group == 0) {
      if (grains > 1) k = model_.nominalStiffness_N_m(0.01 * d, 0.5 * d);
      for (const ContactModel& w : wallModels_)
        k = std::max(k, w.nominalStiffness_N_m(0.01 * d, 0.5 * d));
      if (boundaryBodies)
        for (const ContactModel& m : boundaryModels_)
          k = std::max(k, m.nominalStiffness_N_m(0.01 * d, 0.5 * d));
    } else if (grains > 0) {
      k = boundaryModels_[b.group - 1].nominalStiffness_N_m(0.01 * d, 0.5 * d);
    }
    if (!(k > 0.0)) continue;
    const double K = springs * k;
    // Those springs at the surface point and in the direction that turn the body hardest, against
    // its least moment (Avatar::turningRadius_vox). The bounding radius there shortened an
    // elongated grain's step for nothing: its least moment is about its long axis, which no force
    // turns over its whole length (Hamburg-like grains: a 1.38 times longer step).
    const double r = b.avatar->turningRadius_vox() * b.avatar->voxelSize_m();
    dt = std::min(dt, 2.0 * std::sqrt(b.mass_kg / K));
    dt = std::min(dt, 2.0 * std::sqrt(b.inertia_kgm2.minCoeff() / (K * r * r)));
  }
  return dt;
}

void Simulation::checkTimeStep() const {
  const double limit = criticalTimeStep_s();
  if (options_.timeStep_s > limit && !options_.allowUnstableTimeStep)
    throw std::runtime_error("time step " + format(options_.timeStep_s) +
                             " s exceeds the critical estimate " + format(limit) +
                             " s (2 sqrt(m/K) over the bodies); use a step <= " + format(limit) +
                             " s, or force it (allowUnstableTimeStep / --force-time-step)");
}

double Simulation::relativeMotion_m(const Body& a, const Body& b,
                                    const Eigen::Vector3d& shift) const {
  Eigen::Vector3d v = a.velocity_m_s - b.velocity_m_s;
  if (cell_.enabled) v += cell_.flowVelocity_m_s(a.position_m - b.position_m - shift);
  return (v.norm() + a.angularVelocity_rad_s().norm() * a.avatar->boundingRadius_m() +
          b.angularVelocity_rad_s().norm() * b.avatar->boundingRadius_m()) *
         options_.timeStep_s;
}

Eigen::Vector3d Simulation::imageShift_m(const CandidatePair& p) const {
  if (!cell_.enabled) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(p.image[0], p.image[1], p.image[2]).cwiseProduct(cell_.size_m);
}

void Simulation::rebuildPairs() {
  if (cell_.enabled)
    for (Body& b : bodies_) b.position_m = cell_.wrap(b.position_m);
  std::vector<CandidatePair> candidates = broadPhase_.build(bodies_, cell_);
  // Boundary bodies (membrane spheres) never touch each other: their bonds hold them.
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](const CandidatePair& p) {
                                    return bodies_[p.a].group > 0 && bodies_[p.b].group > 0;
                                  }),
                   candidates.end());
  std::vector<PairState> next(candidates.size());
  auto old = pairs_.begin();
  for (std::size_t n = 0; n < candidates.size(); ++n) {
    next[n].key = candidates[n];
    while (old != pairs_.end() && old->key < candidates[n]) ++old;
    // Histories follow the pair (a, b), whatever periodic image it is seen through now.
    if (old != pairs_.end() && old->key.a == candidates[n].a && old->key.b == candidates[n].b) {
      next[n].records = std::move(old->records);
      next[n].clearance_m = old->clearance_m;
    }
  }
  pairs_.swap(next);
}

void Simulation::updateWallCandidates() {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    std::vector<WallContact> next;
    auto old = wallContacts_[w].begin();
    for (uint32_t i = 0; i < bodies_.size(); ++i) {
      if (bodies_[i].group > 0) continue;  // membrane rows are fixed to the platens instead
      Eigen::Vector3d g;
      if (walls_[w].phi_m(bodies_[i].position_m, g) > bodies_[i].avatar->boundingRadius_m())
        continue;
      WallContact c;
      c.body = i;
      while (old != wallContacts_[w].end() && old->body < i) ++old;
      if (old != wallContacts_[w].end() && old->body == i) {
        c.records = std::move(old->records);
        c.clearance_m = old->clearance_m;
      }
      next.push_back(std::move(c));
    }
    wallContacts_[w].swap(next);
  }
}

void Simulation::step() {
  if (!timeStepChecked_) {
    checkTimeStep();
    timeStepChecked_ = true;
  }
  const double dt = options_.timeStep_s;
  if (broadPhase_.needsRebuild(bodies_, cell_)) rebuildPairs();
  updateWallCandidates();

  // Contacts: every pair independent, each writing only its own state.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, pairs_.size(), 16),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
          PairState& p = pairs_[n];
          p.result = PairResult();
          const Body& a = bodies_[p.key.a];
          const Body& b = bodies_[p.key.b];
          const Eigen::Vector3d shift = imageShift_m(p.key);
          const double reach = a.avatar->boundingRadius_m() + b.avatar->boundingRadius_m();
          if ((a.position_m - b.position_m - shift).squaredNorm() > reach * reach) {
            p.records.clear();
            continue;
          }
          if (p.clearance_m > 0.0) {
            p.clearance_m -= relativeMotion_m(a, b, shift);
            if (p.clearance_m > 0.0) continue;  // cannot touch yet: nothing to compute
          }
          const ContactSide sa = grainSide(
              a, Eigen::Vector3d::Zero(),
              cell_.enabled ? cell_.flowVelocity_m_s(a.position_m) : Eigen::Vector3d::Zero());
          const ContactSide sb =
              grainSide(b, shift,
                        cell_.enabled ? cell_.flowVelocity_m_s(b.position_m + shift)
                                      : Eigen::Vector3d::Zero());
          const int group = std::max(a.group, b.group);
          collide(sa, sb, group > 0 ? boundaryModels_[group - 1] : model_, options_.narrowPhase, dt,
                  p.records, p.result);
          p.result.checked = true;
          p.clearance_m = p.result.clearance_m;
        }
      });
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const ContactSide sw = wallSide(walls_[w]);
    auto& list = wallContacts_[w];
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, list.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t n = r.begin(); n < r.end(); ++n) {
                          WallContact& c = list[n];
                          c.result = PairResult();
                          const Body& b = bodies_[c.body];
                          if (c.clearance_m > 0.0) {
                            const Wall& wall = walls_[w];
                            c.clearance_m -=
                                ((b.velocity_m_s - wall.velocity_m_s).norm() +
                                 std::abs(wall.radialVelocity_m_s) +
                                 b.angularVelocity_rad_s().norm() * b.avatar->boundingRadius_m()) *
                                dt;
                            if (c.clearance_m > 0.0) continue;
                          }
                          collide(grainSide(b), sw, wallModels_[w], options_.narrowPhase, dt,
                                  c.records, c.result);
                          c.clearance_m = c.result.clearance_m;
                        }
                      });
  }

  // Sum in a fixed order: the same floating-point result for any thread count.
  stats_ = StepStatistics();
  std::vector<double> stiffness(bodies_.size(), 0.0);
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    force_[i] = bodies_[i].mass_kg * options_.gravity_m_s2;
    torque_[i].setZero();
  }
  stats_.pairs = pairs_.size();
  for (const PairState& p : pairs_) {
    const PairResult& r = p.result;
    force_[p.key.a] += r.forceA_N;
    force_[p.key.b] -= r.forceA_N;
    torque_[p.key.a] += r.torqueA_Nm;
    torque_[p.key.b] += r.torqueB_Nm;
    stiffness[p.key.a] += r.stiffness_N_m;
    stiffness[p.key.b] += r.stiffness_N_m;
    stats_.nodeChecks += r.nodeChecks;
    stats_.deepNodes += r.deepNodes;
    stats_.contacts += p.records.size();
    const bool grainPair = bodies_[p.key.a].group == 0 && bodies_[p.key.b].group == 0;
    stats_.touchingPairs += p.records.empty() || !grainPair ? 0 : 1;
    stats_.checkedPairs += p.result.checked ? 1 : 0;
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wallForce_[w].setZero();
    wallNormalForce_[w] = 0.0;
    wallMoment_[w].setZero();
    for (const WallContact& c : wallContacts_[w]) {
      // The contact force's moment about the wall point: -(torque about the body's centroid
      // + (centroid - point) x force on the body).
      wallMoment_[w] -= c.result.torqueA_Nm +
                        (bodies_[c.body].position_m - walls_[w].point_m).cross(c.result.forceA_N);
      force_[c.body] += c.result.forceA_N;
      torque_[c.body] += c.result.torqueA_Nm;
      stiffness[c.body] += c.result.stiffness_N_m;
      wallForce_[w] -= c.result.forceA_N;
      wallNormalForce_[w] += c.result.normalForce_N;
      stats_.nodeChecks += c.result.nodeChecks;
      stats_.deepNodes += c.result.deepNodes;
      stats_.contacts += c.records.size();
    }
  }
  if (external_) external_(*this, force_);
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (stiffness[i] > 0.0)
      stats_.largestStiffnessRatio = std::max(
          stats_.largestStiffnessRatio, dt / (2.0 * std::sqrt(bodies_[i].mass_kg / stiffness[i])));

  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, bodies_.size(), 64),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const Eigen::Vector3d flow = cell_.enabled ? cell_.flowVelocity_m_s(bodies_[i].position_m)
                                                     : Eigen::Vector3d::Zero();
          integrateBody(bodies_[i], force_[i], torque_[i], flow, options_.damping, dt);
        }
      });
  for (Wall& w : walls_) w.advance(dt);
  if (cell_.enabled) {
    cell_.servo(contactStress_Pa().diagonal());
    cell_.advance(dt);
  }
  time_s_ += dt;
  ++step_;
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (!bodies_[i].position_m.allFinite() || !bodies_[i].velocity_m_s.allFinite())
      throw std::runtime_error(
          "step " + std::to_string(step_) + ": body " + std::to_string(i) +
          " has a non-finite position or velocity: the run is unstable; reduce the time step "
          "(critical estimate " +
          format(criticalTimeStep_s()) + " s)");
}

void Simulation::run(const RunOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto lastReport = start;
  for (std::size_t n = 0; n < o.steps; ++n) {
    step();
    if (o.everyStep) o.everyStep(*this);
    if (o.checkpointEvery && !o.checkpointPath.empty() && (n + 1) % o.checkpointEvery == 0)
      saveCheckpoint(o.checkpointPath);
    const auto now = Clock::now();
    if (o.progress &&
        (std::chrono::duration<double>(now - lastReport).count() >= o.progressEvery_s ||
         n + 1 == o.steps)) {
      lastReport = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = double(n + 1) / std::max(elapsed, 1e-9);
      *o.progress << "step " << step_ << "  t = " << format(time_s_) << " s  " << format(rate)
                  << " steps/s  " << format(double(o.steps - n - 1) / rate) << " s left\n"
                  << std::flush;
    }
  }
}

Eigen::Matrix3d Simulation::contactStress_Pa(double volume_m3) const {
  const double v = volume_m3 > 0.0 ? volume_m3 : (cell_.enabled ? cell_.volume_m3() : 0.0);
  if (!(v > 0.0))
    throw std::invalid_argument("contact stress needs a volume (m^3) outside a periodic cell");
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const PairState& p : pairs_) {
    if (p.records.empty() || bodies_[p.key.a].group > 0 || bodies_[p.key.b].group > 0) continue;
    const Eigen::Vector3d branch =
        bodies_[p.key.a].position_m - bodies_[p.key.b].position_m - imageShift_m(p.key);
    s += p.result.forceA_N * branch.transpose();
  }
  return s / v;
}

std::vector<ContactOutput> Simulation::contacts() const {
  std::vector<ContactOutput> out;
  for (const PairState& p : pairs_) {
    const Body &a = bodies_[p.key.a], &b = bodies_[p.key.b];
    const Eigen::Vector3d branch = a.position_m - b.position_m - imageShift_m(p.key);
    for (const ContactRecord& r : p.records) {
      if (a.group == 0 && b.group == 0) {
        out.push_back({p.key.a, p.key.b, r.point_m, r.normal, r.force_N, branch, r.overlap_m});
        continue;
      }
      // A boundary body: reported like a wall contact, on the grain, branch from the point.
      const bool grainIsA = a.group == 0;
      const double sign = grainIsA ? 1.0 : -1.0;
      const Body& grain = grainIsA ? a : b;
      out.push_back({grainIsA ? p.key.a : p.key.b, grainIsA ? p.key.b : p.key.a, r.point_m,
                     sign * r.normal, sign * r.force_N, grain.position_m - r.point_m, r.overlap_m});
    }
  }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (const WallContact& c : wallContacts_[w])
      for (const ContactRecord& r : c.records)
        out.push_back({c.body, -1 - int64_t(w), r.point_m, r.normal, r.force_N,
                       bodies_[c.body].position_m - r.point_m, r.overlap_m});
  return out;
}

double Simulation::kineticEnergy_J() const {
  double e = 0.0;
  for (const Body& b : bodies_) e += b.kineticEnergy_J();
  return e;
}

}  // namespace avatar
