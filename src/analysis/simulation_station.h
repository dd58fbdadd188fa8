// A running simulation as a load station: body index as the grain id (membrane spheres left
// out), and its contacts (walls included with b = -1 - wall index, membrane spheres with
// b = -1 - walls - body index).
#pragma once

#include "avatar/dem/analysis/station.h"
#include "avatar/dem/simulation.h"

namespace avatar {

Station stationOf(const Simulation& sim);
/// Only the contacts (what the contact-force stress needs, without copying the grains).
std::vector<StationContact> stationContacts(const Simulation& sim);

}  // namespace avatar
