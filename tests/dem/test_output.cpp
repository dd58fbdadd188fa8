// Run outputs: the grain VTK holds every grain's mesh with its id, the contact VTK one line per
// contact, the time series one row per record with a column triple per wall, the state round trip.
#include "../test_helpers.h"
#include "avatar/dem/dem_output.h"
#include "avatar/vdb/level_set_mesh.h"
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace avatar;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("VTK, CSV and state outputs describe the simulation", "[dem][output]") {
  const std::string dir = test::tempFolder("dem-output");
  const AvatarPtr s = test::sphereAvatar(10, 1e-4);
  const double d = s->equivalentDiameter_vox() * 1e-4;
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -9.81);
  o.timeStep_s = 1e-5;
  o.contact.normalStiffness_N_m = 20.0;
  Simulation sim(
      {makeBody(s, Eigen::Vector3d(0, 0, 0.499 * d)), makeBody(s, Eigen::Vector3d(0, 0, 1.49 * d))},
      o);
  sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), o.contact, "floor"));
  TimeSeries series;
  for (int n = 0; n < 3; ++n) {
    sim.step();
    series.record(sim);
  }
  REQUIRE(sim.contacts().size() >= 2);  // ball on the floor, ball on ball
  series.write(dir + "/ts.csv");
  GrainVtkWriter vtk;
  vtk.write(dir + "/g.vtk", sim);
  writeContactsVtk(dir + "/c.vtk", sim);

  const std::string csv = slurp(dir + "/ts.csv");
  CHECK(csv.rfind("step,time_s,kinetic_energy_J,contacts,touching_pairs,floor_fx_N,floor_fy_N,"
                  "floor_fz_N,floor_normal_N\n",
                  0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);
  const std::string g = slurp(dir + "/g.vtk");
  const std::size_t perGrain = surfaceMesh(*s).triangles.size();
  CHECK(g.find("POLYGONS " + std::to_string(2 * perGrain)) != std::string::npos);
  CHECK(g.find("SCALARS grain_id int 1") != std::string::npos);
  CHECK(g.find("VECTORS rotation_vector_rad double") != std::string::npos);
  const std::string c = slurp(dir + "/c.vtk");
  CHECK(c.find("LINES " + std::to_string(sim.contacts().size())) != std::string::npos);

  // The state round trip keeps positions and orientations to the last bit.
  const GrainState state = grainState(sim, [](const Avatar*) { return std::string("ball"); });
  writeGrainState(dir + "/state.txt", state);
  const GrainState back = readGrainState(dir + "/state.txt");
  REQUIRE(back.grains.size() == 2);
  CHECK(back.grains[1].position_m == state.grains[1].position_m);
  CHECK(back.grains[1].orientation.coeffs() == state.grains[1].orientation.coeffs());
}
