#include "avatar/dem/analysis/simulation_station.h"

namespace avatar {

Station stationOf(const Simulation& sim) {
  Station s;
  s.grains.reserve(sim.bodies().size());
  for (std::size_t i = 0; i < sim.bodies().size(); ++i)
    s.grains.push_back(
        {static_cast<int64_t>(i), sim.bodies()[i].position_m, sim.bodies()[i].orientation});
  for (const ContactOutput& c : sim.contacts())
    s.contacts.push_back({c.a, c.b, c.point_m, c.normal, c.force_N, c.branch_m});
  return s;
}

}  // namespace avatar
