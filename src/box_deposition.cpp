#include "avatar/dem/box_deposition.h"

#include "avatar/vdb/avatar_builders.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace avatar {
AvatarPtr makeIrregularGrain(double diameter_vox, uint32_t seed, const AvatarOptions& options) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> axis(0.7, 1.0), amp(-0.12, 0.12);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d semi(axis(rng), axis(rng), axis(rng));
  Eigen::Vector3d dirs[4];
  double amps[4];
  for (int k = 0; k < 4; ++k) {
    dirs[k] = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    amps[k] = amp(rng);
  }
  const double r0 = 0.5 * diameter_vox / std::cbrt(semi.prod());
  AvatarOptions o = options;
  o.seed = seed;
  return makeStarShapedAvatar(
      [&](const Eigen::Vector3d& u) {
        double r = r0 / u.cwiseQuotient(semi).norm();
        for (int k = 0; k < 4; ++k) r *= 1.0 + amps[k] * std::pow(u.dot(dirs[k]), 3);
        return r;
      },
      o);
}

Simulation makeBoxDeposition(const std::vector<AvatarPtr>& library, const BoxDepositionOptions& o) {
  if (library.empty()) throw std::invalid_argument("box deposition: empty avatar library");
  if (o.grainsAcross < 1)
    throw std::invalid_argument("box deposition: grainsAcross must be at least 1");
  double rMax = 0.0;
  for (const AvatarPtr& a : library) rMax = std::max(rMax, a->boundingRadius_m());
  const double spacing = 2.1 * rMax;
  const double width = spacing * double(o.grainsAcross);
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, library.size() - 1);
  std::vector<Body> bodies;
  for (std::size_t n = 0; n < o.grains; ++n) {
    const std::size_t i = n % o.grainsAcross, j = (n / o.grainsAcross) % o.grainsAcross;
    const std::size_t k = n / (o.grainsAcross * o.grainsAcross);
    const Eigen::Vector3d p((double(i) + 0.5) * spacing, (double(j) + 0.5) * spacing,
                            (double(k) + 0.5) * spacing);
    bodies.push_back(makeBody(library[pick(rng)], p, randomOrientation(rng)));
  }
  SimulationOptions so;
  so.gravity_m_s2 = Eigen::Vector3d(0, 0, -o.gravity_m_s2);
  so.contact = o.contact;
  so.narrowPhase.mode = o.mode;
  so.damping = {Damping::Kind::NonViscous, o.damping};
  so.timeStep_s = o.timeStep_s > 0.0 ? o.timeStep_s : 1.0;  // 1.0: replaced below
  so.allowUnstableTimeStep = o.allowUnstableTimeStep;
  Simulation sim(bodies, so);
  sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), o.contact, "floor"));
  sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), o.contact, "x-"));
  sim.addWall(planeWall(Eigen::Vector3d(width, 0, 0), -Eigen::Vector3d::UnitX(), o.contact, "x+"));
  sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), o.contact, "y-"));
  sim.addWall(planeWall(Eigen::Vector3d(0, width, 0), -Eigen::Vector3d::UnitY(), o.contact, "y+"));
  if (!(o.timeStep_s > 0.0)) sim.setTimeStep(sim.criticalTimeStep_s());
  return sim;
}

}  // namespace avatar
