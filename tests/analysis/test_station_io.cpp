// Station, tracking and contact tables: written files read back to the same doubles, and bad
// input refused with a message that names the file, the line and the column.
#include "../test_helpers.h"
#include "avatar/dem/analysis/station.h"

#include <catch2/catch.hpp>

#include <fstream>

using namespace avatar;

namespace {

std::string writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("station and contact tables round-trip exactly", "[analysis]") {
  const std::string dir = test::tempFolder("station-io");
  Station s;
  s.grains = {{4, {1e-3, 2e-3, 3e-3}, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5)},
              {2, {1.0 / 3, 0, -7e-4}, Eigen::Quaterniond::Identity()}};
  sortById(s.grains, "test");
  writeStation(dir + "/s.csv", s);
  const Station r = readStation(dir + "/s.csv");
  REQUIRE(r.grains.size() == 2);
  CHECK(r.grains[0].id == 2);
  CHECK(r.grains[0].centroid_m.x() == s.grains[0].centroid_m.x());
  CHECK(r.grains[1].orientation.coeffs() == s.grains[1].orientation.coeffs());
  std::vector<StationContact> c = {{2, -1, {1, 2, 3}, {0, 0, 1}, {0.1, 0.2, 0.3}, {4, 5, 6}}};
  writeContacts(dir + "/c.csv", c);
  const std::vector<StationContact> rc = readContacts(dir + "/c.csv");
  REQUIRE(rc.size() == 1);
  CHECK(rc[0].b == -1);
  CHECK(rc[0].force_N == c[0].force_N);
  CHECK(rc[0].branch_m == c[0].branch_m);
}

TEST_CASE("bad station tables are refused naming file, line and column", "[analysis]") {
  const std::string dir = test::tempFolder("station-bad");
  const std::string header = "id,x_m,y_m,z_m,qw,qx,qy,qz\n";
  const std::string nan =
      writeText(dir + "/nan.csv", header + "1,0,0,0,1,0,0,0\n2,0,abc,0,1,0,0,0\n");
  CHECK_THAT(errorOf([&] { readStation(nan); }),
             Catch::Contains("nan.csv:3") && Catch::Contains("'y_m'"));
  const std::string missing =
      writeText(dir + "/missing.csv", "id,x_m,y_m,qw,qx,qy,qz\n1,0,0,1,0,0,0\n");
  CHECK_THAT(errorOf([&] { readStation(missing); }), Catch::Contains("missing column 'z_m'"));
  const std::string twice =
      writeText(dir + "/twice.csv", header + "1,0,0,0,1,0,0,0\n1,1,0,0,1,0,0,0\n");
  CHECK_THAT(errorOf([&] { readStation(twice); }), Catch::Contains("grain id 1 appears twice"));
  const std::string ragged = writeText(dir + "/ragged.csv", header + "1,0,0,0,1,0,0\n");
  CHECK_THAT(errorOf([&] { readStation(ragged); }), Catch::Contains("ragged.csv:2"));
  const std::string zeroQ = writeText(dir + "/q.csv", header + "1,0,0,0,0,0,0,0\n");
  CHECK_THAT(errorOf([&] { readStation(zeroQ); }), Catch::Contains("quaternion"));
  const std::string contacts = writeText(
      dir + "/c.csv",
      "a,b,x_m,y_m,z_m,nx,ny,nz,fx_N,fy_N,fz_N,dx_m,dy_m,dz_m\n0,1,0,0,0,0,0,2,1,0,0,0,0,0\n");
  CHECK_THAT(errorOf([&] { readContacts(contacts); }), Catch::Contains("unit vector"));
  CHECK_THAT(errorOf([&] { readStation(dir + "/absent.csv"); }), Catch::Contains("absent.csv"));
}
