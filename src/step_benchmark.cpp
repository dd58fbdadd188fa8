#include "avatar/dem/step_benchmark.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/periodic_packing.h"
#include "avatar/vdb/avatar_builders.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace avatar {

namespace {

/// Builds with node spacings until the node count is within 1 % of the target (the count goes as
/// spacing^-2, so a few secant steps from the first guess reach it).
AvatarPtr withNodeCount(const std::function<AvatarPtr(float)>& build, float firstSpacing_vox,
                        std::size_t target) {
  float spacing = firstSpacing_vox;
  AvatarPtr a;
  for (int it = 0; it < 6; ++it) {
    a = build(spacing);
    const double ratio = double(a->nodeCount()) / double(target);
    if (std::abs(ratio - 1.0) < 0.01) break;
    spacing *= float(std::sqrt(ratio));
  }
  return a;
}

AvatarOptions benchOptions(int cells, double density_kg_m3) {
  if (cells < 4) throw std::invalid_argument("step benchmark: at least 4 cells across the grain");
  AvatarOptions o;
  o.material.voxelSize_m = 2.0 * kBenchGrainRadius_m / cells;
  o.material.density_kg_m3 = density_kg_m3;
  return o;
}

std::size_t nodeTarget(int cells, std::size_t targetNodes) {
  return targetNodes ? targetNodes : std::size_t(std::lround(M_PI * cells * cells));
}

}  // namespace

AvatarPtr benchSuperellipsoid(int cells, std::size_t targetNodes, double density_kg_m3) {
  AvatarOptions o = benchOptions(cells, density_kg_m3);
  const std::size_t target = nodeTarget(cells, targetNodes);
  const Eigen::Vector3d axes = 0.5 * cells * Eigen::Vector3d(1.0, 0.8, 0.7);
  const float first =
      float(std::sqrt(4.0 * M_PI * std::pow(axes.prod(), 2.0 / 3.0) / (0.9 * double(target))));
  return withNodeCount(
      [&](float spacing) {
        o.nodeSpacing_vox = spacing;
        return makeSuperquadricAvatar(axes, 0.8, 0.8, o);
      },
      first, target);
}

AvatarPtr benchIrregularGrain(int cells, uint32_t seed, std::size_t targetNodes,
                              double density_kg_m3) {
  AvatarOptions o = benchOptions(cells, density_kg_m3);
  const std::size_t target = nodeTarget(cells, targetNodes);
  const double d = 0.8 * cells;
  const float first = float(std::sqrt(M_PI * d * d / (0.9 * double(target))));
  return withNodeCount(
      [&](float spacing) {
        o.nodeSpacing_vox = spacing;
        return makeIrregularGrain(d, seed, o);
      },
      first, target);
}

std::vector<Body> bodiesFromState(const GrainState& state,
                                  const std::map<std::string, AvatarPtr>& avatars, bool distinct) {
  std::vector<Body> bodies;
  bodies.reserve(state.grains.size());
  for (const GrainPlacement& g : state.grains) {
    const auto it = avatars.find(g.avatarId);
    if (it == avatars.end())
      throw std::invalid_argument("state names avatar '" + g.avatarId + "', which was not loaded");
    AvatarPtr a = distinct ? std::make_shared<const Avatar>(*it->second) : it->second;
    bodies.push_back(makeBody(std::move(a), g.position_m, g.orientation));
  }
  return bodies;
}

StepBenchResult timeSteps(Simulation& sim, std::size_t steps) {
  sim.step();
  StepBenchResult r;
  r.grains = sim.bodies().size();
  r.steps = steps;
  double checks = 0.0, touching = 0.0, checked = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t n = 0; n < steps; ++n) {
    sim.step();
    checks += double(sim.statistics().nodeChecks);
    touching += double(sim.statistics().touchingPairs);
    checked += double(sim.statistics().checkedPairs);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.secondsPerStep = seconds / double(steps);
  r.nodeChecksPerStep = checks / double(steps);
  r.touchingPairs = std::size_t(touching / double(steps) + 0.5);
  r.candidatePairs = sim.statistics().pairs;
  r.checkedPairs = checked / double(steps);
  r.coordination = 2.0 * touching / double(steps) / double(r.grains);
  double nodes = 0.0;
  for (const Body& b : sim.bodies()) nodes += double(b.avatar->nodeCount());
  r.nodesPerGrain = nodes / double(r.grains);
  return r;
}

MembraneSpecimen membraneSpecimen(const GrainState& periodic,
                                  const std::map<std::string, AvatarPtr>& avatars,
                                  std::size_t grains, std::size_t membraneSpheres,
                                  const SimulationOptions& options, double pressure_Pa) {
  if (!periodic.periodicCell_m)
    throw std::invalid_argument("membrane specimen: the packing must be periodic (a cell line)");
  const Eigen::Vector3d cell = *periodic.periodicCell_m;
  // Tiles enough for a cylinder of `grains` with H = 4 R at the packing's density.
  const double perGrain = cell.prod() / double(periodic.grains.size());
  const double radius = std::cbrt(double(grains) * perGrain / (4 * M_PI));
  std::array<int, 3> tiles;
  for (int a = 0; a < 3; ++a) tiles[a] = int(std::ceil((a == 2 ? 4.4 : 2.2) * radius / cell(a)));
  const GrainState tiled = tilePeriodic(periodic, tiles);
  const Eigen::Vector3d box = cell.cwiseProduct(Eigen::Vector3d(tiles[0], tiles[1], tiles[2]));
  const Eigen::Vector3d centre = 0.5 * box;
  // Nearest first in the cylinder's own metric: max(r / R, |z - zc| / 2R).
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < tiled.grains.size(); ++i) {
    const Eigen::Vector3d d = tiled.grains[i].position_m - centre;
    order.emplace_back(std::max(std::hypot(d.x(), d.y()), 0.5 * std::abs(d.z())), i);
  }
  if (order.size() < grains) throw std::invalid_argument("membrane specimen: packing too small");
  std::nth_element(order.begin(), order.begin() + grains, order.end());
  order.resize(grains);
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  GrainState kept;
  for (const auto& o : order) kept.grains.push_back(tiled.grains[o.second]);
  std::vector<Body> bodies = bodiesFromState(kept, avatars);
  double rMax = 0.0, zMin = 1e300, zMax = -1e300, diameter = 0.0;
  for (const Body& b : bodies) {
    const Eigen::Vector3d d = b.position_m - centre;
    rMax = std::max(rMax, std::hypot(d.x(), d.y()));
    zMin = std::min(zMin, b.position_m.z());
    zMax = std::max(zMax, b.position_m.z());
    diameter += b.avatar->equivalentDiameter_vox() * b.avatar->voxelSize_m();
  }
  diameter /= double(bodies.size());
  MembraneOptions m;
  m.axisPoint_m = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
  m.bottom_m = zMin - 0.5 * diameter;
  m.top_m = zMax + 0.5 * diameter;
  // Sphere radius for about `membraneSpheres` spheres: N = pi R H / (sqrt 3 r^2).
  const double around = rMax + 0.5 * diameter;
  m.sphereRadius_m = std::sqrt(M_PI * around * (m.top_m - m.bottom_m) /
                               (std::sqrt(3.0) * double(membraneSpheres)));
  const double voxel = bodies[0].avatar->voxelSize_m();
  AvatarOptions ao;
  ao.material.voxelSize_m = voxel;
  // A membrane of sphere avatars of nominal radius r (the avatar's own diameter is what counts).
  AvatarPtr sphere;
  auto fit = [&](double radius_m) {
    sphere = makeSphereAvatar(2 * radius_m / voxel, ao);
    m.sphereRadius_m = 0.5 * sphere->equivalentDiameter_vox() * voxel;
    m.radius_m = around + m.sphereRadius_m;
    return std::make_unique<Membrane>(m);
  };
  MembraneSpecimen out;
  out.pressure_Pa = pressure_Pa;
  out.membrane = fit(m.sphereRadius_m);
  // The lattice rounds rows and rings: one correction of the radius towards the count asked.
  const double ratio = double(out.membrane->spheres()) / double(membraneSpheres);
  if (std::abs(ratio - 1) > 0.01) out.membrane = fit(m.sphereRadius_m * std::sqrt(ratio));
  const std::vector<Body> spheres = out.membrane->makeBodies(sphere, bodies.size());
  bodies.insert(bodies.end(), spheres.begin(), spheres.end());
  SimulationOptions so = options;
  so.boundaryContact = {options.contact};
  so.boundaryContact[0].tangentialLaw = "none";
  out.simulation = std::make_unique<Simulation>(bodies, so);
  out.simulation->addWall(planeWall(Eigen::Vector3d(0, 0, m.bottom_m), Eigen::Vector3d::UnitZ(),
                                    options.contact, "bottom"));
  out.simulation->addWall(planeWall(Eigen::Vector3d(0, 0, m.top_m), -Eigen::Vector3d::UnitZ(),
                                    options.contact, "platen"));
  const Membrane* membrane = out.membrane.get();
  out.simulation->setExternalForces(
      [membrane, pressure_Pa](const Simulation& sim, std::vector<Eigen::Vector3d>& f) {
        membrane->addForces(sim.bodies(), pressure_Pa, f);
      });
  return out;
}

}  // namespace avatar
