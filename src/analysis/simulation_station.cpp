#include "avatar/dem/analysis/simulation_station.h"

namespace avatar {

std::vector<StationContact> stationContacts(const Simulation& sim) {
  // Membrane spheres are boundary, like walls: numbered below the walls' negative ids.
  const int64_t walls = static_cast<int64_t>(sim.walls().size());
  std::vector<StationContact> out;
  for (const ContactOutput& c : sim.contacts()) {
    const bool boundary = c.b >= 0 && sim.bodies()[c.b].group > 0;
    out.push_back(
        {c.a, boundary ? -1 - walls - c.b : c.b, c.point_m, c.normal, c.force_N, c.branch_m});
  }
  return out;
}

Station stationOf(const Simulation& sim) {
  Station s;
  s.grains.reserve(sim.bodies().size());
  for (std::size_t i = 0; i < sim.bodies().size(); ++i)
    if (sim.bodies()[i].group == 0)
      s.grains.push_back(
          {static_cast<int64_t>(i), sim.bodies()[i].position_m, sim.bodies()[i].orientation});
  s.contacts = stationContacts(sim);
  return s;
}

}  // namespace avatar
