#include "avatar/dem/periodic_packing.h"

#include "avatar/dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <random>
#include <stdexcept>
#include <vector>

namespace avatar {
namespace {

// The friction ramp: from the compaction friction down by kRampStep per step while the porosity
// is above the target. Lowered slowly, the packing creeps at the servo's pressure and its
// porosity falls with the friction, so the ramp stops at the target within what the packing
// moves in the steps it takes to come to rest (the next phase's higher friction arrests it).
void densify(Simulation& sim, const std::function<double()>& porosity,
             const PeriodicPackingOptions& o, std::size_t& steps) {
  // 0.5 to 0 in 20,000 steps: about the compression's own length, slow enough that the miss is
  // a few 1e-4 (measured at 100 spheres, 50 and 400 kPa).
  constexpr double kRampStep = 2.5e-5;
  ContactParameters c = sim.options().contact;
  double friction = o.compactionFriction;
  // At friction 0 it goes on: a packing jammed with friction creeps on towards the frictionless
  // density for a while (100 spheres at 50 kPa: 0.386 when the ramp reaches 0).
  for (std::size_t n = 0; porosity() > o.targetPorosity && n < o.maxSteps; ++n) {
    if (friction > 0.0) {  // at 0 the law stays as it is (setting it re-checks the time step)
      friction = std::max(0.0, friction - kRampStep);
      c.friction = friction;
      sim.setContactParameters(c);
    }
    sim.step();
    ++steps;
  }
}

}  // namespace

PeriodicPacking packPeriodic(const std::vector<AvatarPtr>& avatars,
                             const std::vector<std::string>& ids, const PeriodicPackingOptions& o) {
  if (o.grains < 2) throw std::invalid_argument("a periodic packing needs at least 2 grains");
  if (avatars.empty() || avatars.size() != ids.size())
    throw std::invalid_argument("a periodic packing needs one id per avatar");
  double reach = 0.0, solid = 0.0;
  for (const AvatarPtr& a : avatars) reach = std::max(reach, a->boundingRadius_m());
  const int perAxis = std::max(3, int(std::ceil(std::cbrt(double(o.grains)))));
  const double spacing = 2.05 * reach;
  std::mt19937 rng(o.seed);
  // The seed places the avatars on the lattice at random and jitters the sites (by up to 0.02
  // reach, inside the 0.05 reach gap): with orientations alone, spheres of any seed packed the
  // same (realisations without scatter).
  std::vector<std::size_t> which(o.grains);
  for (std::size_t g = 0; g < which.size(); ++g) which[g] = g % avatars.size();
  std::shuffle(which.begin(), which.end(), rng);
  std::uniform_real_distribution<double> jitter(-0.02 * reach, 0.02 * reach);
  std::vector<Body> bodies;
  for (int k = 0; k < perAxis && bodies.size() < o.grains; ++k)
    for (int j = 0; j < perAxis && bodies.size() < o.grains; ++j)
      for (int i = 0; i < perAxis && bodies.size() < o.grains; ++i) {
        const Eigen::Vector3d site = spacing * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        const Eigen::Vector3d shift(jitter(rng), jitter(rng), jitter(rng));
        bodies.push_back(
            makeBody(avatars[which[bodies.size()]], site + shift, randomOrientation(rng)));
      }

  SimulationOptions so;
  so.timeStep_s = o.timeStep_s;
  so.contact = o.contact;
  so.contact.friction = o.compactionFriction;  // 0 (frictionless) packs densest
  so.narrowPhase.mode = o.contactMode;
  so.damping = {Damping::Kind::NonViscous, 0.4};
  Simulation sim(bodies, so);
  PeriodicCell cell;
  cell.enabled = true;
  cell.size_m = Eigen::Vector3d::Constant(perAxis * spacing);
  cell.stressControlled = {true, true, true};
  cell.targetStress_Pa = Eigen::Vector3d::Constant(o.pressure_Pa);
  cell.maxStrainRate_1_s = o.maxStrainRate_1_s;
  cell.servoGain = 1.0;
  sim.setPeriodicCell(cell);

  PeriodicPacking out;
  auto meanStress = [&] { return sim.contactStress_Pa().trace() / 3.0; };
  auto coordination = [&] {  // 2 x touching pairs / grains
    return 2.0 * double(sim.statistics().touchingPairs) / double(bodies.size());
  };
  // The rest test: the pressure within 2 % of the target and the coordination above 3.5 for
  // kCalmSteps steps running. Per node the pressure is the mean of the last kCalmSteps steps
  // (its steps scatter +-2 % as nodes touch and part), counted once that many are in.
  constexpr std::size_t kCalmSteps = 200;
  const bool perNode = o.contactMode == ContactMode::PerNode;
  std::vector<double> recent;  // per node: the last kCalmSteps pressures, a ring
  std::size_t next = 0;
  auto heldPressure = [&] {
    if (!perNode) return meanStress();
    if (recent.size() < kCalmSteps) {
      recent.push_back(meanStress());
      if (recent.size() < kCalmSteps) return 0.0;  // not yet a window: not held
    } else {
      recent[next] = meanStress();
      next = (next + 1) % kCalmSteps;
    }
    double sum = 0.0;  // summed afresh: no drift of a running sum over 100,000 steps
    for (double p : recent) sum += p;
    return sum / double(kCalmSteps);
  };
  double held = 0.0;
  auto atRest = [&] {
    held = heldPressure();
    // Coordination above 3.5, not 4: a packing compacted with friction 1 is at rest near 4
    // (measured: 100 spheres at 200 kPa never reached 4.0 in 100,000 steps).
    return std::abs(held - o.pressure_Pa) < 0.02 * o.pressure_Pa && coordination() > 3.5;
  };
  for (const Body& b : sim.bodies()) solid += b.avatar->volume_m3();
  auto porosity = [&] { return 1.0 - solid / sim.periodicCell().volume_m3(); };
  // Phase 1: servo compression at the compaction friction; phase 2: switch friction on and
  // settle. Between them, with a target porosity, the friction ramp.
  for (int phase = 0; phase < 2; ++phase) {
    if (phase == 1 && o.targetPorosity > 0) densify(sim, porosity, o, out.steps);
    if (phase == 1) {
      ContactParameters withFriction = sim.options().contact;
      withFriction.friction = o.contact.friction;
      sim.setContactParameters(withFriction);
    }
    std::size_t calm = 0;
    recent.clear();  // a window of this phase's friction only
    next = 0;
    for (std::size_t n = 0; n < o.maxSteps / 2; ++n) {
      // While the grains are a gas (coordination below 1) the cell closes 20 x faster: at the
      // servo's rate the gaps of the start lattice took the whole first phase (100 spheres at
      // 200 kPa: 55,000 steps to the first contact), so the compaction friction never acted and
      // the packings were unfinished. Affine approach at 20 x 50 / s meets at ~0.3 m/s: overlaps
      // below 0.1 % of D at 1e5 N/m.
      sim.periodicCell().maxStrainRate_1_s =
          (phase == 0 && coordination() < 1.0 ? 20.0 : 1.0) * o.maxStrainRate_1_s;
      sim.step();
      ++out.steps;
      calm = atRest() ? calm + 1 : 0;
      if (o.progress && out.steps % 500 == 0)
        *o.progress << "packing: step " << out.steps << "  p = " << meanStress()
                    << " Pa  coordination " << coordination() << "\n"
                    << std::flush;
      if (calm >= kCalmSteps) {
        if (phase == 0) out.compactionAtRest = true;
        break;
      }
    }
  }
  out.pressure_Pa = perNode && recent.size() == kCalmSteps ? held : meanStress();
  out.coordination = coordination();
  out.solidFraction = solid / sim.periodicCell().volume_m3();
  out.state.periodicCell_m = sim.periodicCell().size_m;
  for (std::size_t n = 0; n < sim.bodies().size(); ++n) {
    const Body& b = sim.bodies()[n];
    out.state.grains.push_back(
        {ids[which[n]], sim.periodicCell().wrap(b.position_m), b.orientation});
  }
  return out;
}

GrainState tilePeriodic(const GrainState& s, const std::array<int, 3>& tiles) {
  if (!s.periodicCell_m) throw std::invalid_argument("tiling needs a periodic state");
  GrainState out;
  const Eigen::Vector3d& c = *s.periodicCell_m;
  out.periodicCell_m = Eigen::Vector3d(c.x() * tiles[0], c.y() * tiles[1], c.z() * tiles[2]);
  for (int k = 0; k < tiles[2]; ++k)
    for (int j = 0; j < tiles[1]; ++j)
      for (int i = 0; i < tiles[0]; ++i)
        for (GrainPlacement g : s.grains) {
          g.position_m += c.cwiseProduct(Eigen::Vector3d(i, j, k));
          out.grains.push_back(g);
        }
  return out;
}

std::array<int, 3> tileCounts(int copies) {
  std::array<int, 3> best = {copies, 1, 1};
  for (int a = 1; a <= copies; ++a)
    for (int b = 1; a * b <= copies; ++b)
      if (copies % (a * b) == 0) {
        const int c = copies / (a * b);
        const int spread = std::max({a, b, c}) - std::min({a, b, c});
        if (spread < std::max({best[0], best[1], best[2]}) - std::min({best[0], best[1], best[2]}))
          best = {a, b, c};
      }
  return best;
}

}  // namespace avatar
