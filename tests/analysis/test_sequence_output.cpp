// The output folder of a sequence analysis: every table and figure of every pair is written
// whole, the band table has one row per pair with the imposed band, the grain table one row per
// grain, and a station sequence with contacts gives the stress and rose tables.
#include "../test_helpers.h"
#include "analysis_fixtures.h"
#include "avatar/dem/analysis/csv_table.h"
#include "avatar/dem/analysis/sequence_analysis.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace avatar;

namespace {

// A band at theta = 60 deg in the x-z plane sheared by `slip`; contacts between lattice
// neighbours closer than 1.3 spacings, with a force along the branch.
Station shearedWithContacts(const Station& s0, double d, double slip, std::mt19937& rng) {
  const Eigen::Vector3d n(std::sin(M_PI / 3), 0, std::cos(M_PI / 3));
  const Eigen::Vector3d m(std::cos(M_PI / 3), 0, -std::sin(M_PI / 3));
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const GrainPose& g : s0.grains) centre += g.centroid_m;
  centre /= double(s0.grains.size());
  std::normal_distribution<double> noise(0.0, 0.01 * d);
  Station s1 = test::moved(
      s0,
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        const double ramp = std::clamp((n.dot(x - centre) + 1.5 * d) / (3 * d), 0.0, 1.0);
        return slip * ramp * m + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      },
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        return std::abs(n.dot(x - centre)) < 1.5 * d
                   ? Eigen::Vector3d(0.5 * slip / (3 * d) * n.cross(m))
                   : Eigen::Vector3d::Zero();
      });
  for (std::size_t a = 0; a < s1.grains.size(); ++a)
    for (std::size_t b = a + 1; b < s1.grains.size(); ++b) {
      const Eigen::Vector3d branch = s1.grains[a].centroid_m - s1.grains[b].centroid_m;
      if (branch.norm() > 1.3 * d) continue;
      s1.contacts.push_back({s1.grains[a].id, s1.grains[b].id,
                             0.5 * (s1.grains[a].centroid_m + s1.grains[b].centroid_m),
                             branch.normalized(), 0.01 * branch.normalized(), branch});
    }
  return s1;
}

std::size_t dataRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n - 1;  // the header
}

bool isPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig + 1, 3) == "PNG";
}

}  // namespace

TEST_CASE("a sequence analysis writes every table and figure, one band row per pair",
          "[analysis]") {
  std::mt19937 rng(9);
  const double d = 3.4e-4;
  const Station s0 = test::latticeStation(14, d, rng);
  const Station s1 = shearedWithContacts(s0, d, 0.3 * d, rng);
  const Station s2 = shearedWithContacts(s1, d, 0.3 * d, rng);
  const std::string dir = test::tempFolder("sequence-output");
  SequenceOptions o;
  o.analysis.grainDiameter_m = d;
  o.labels = {0.0, 0.01, 0.02};
  o.labelName = "axial_strain";
  const std::vector<PairSummary> pairs = analyzeSequence({s0, s1, s2}, o, dir);
  REQUIRE(pairs.size() == 2);
  for (const PairSummary& p : pairs) {
    CHECK(p.bandFromStrain.inclination_deg == Approx(60.0).margin(2.0));
    CHECK(p.hasContacts);
  }
  CHECK(dataRows(dir + "/bands.csv") == 2);
  CHECK(isPng(dir + "/band_inclination.png"));
  for (const char* pair : {"/pair_000_001", "/pair_001_002"}) {
    const std::string p = dir + pair;
    CHECK(dataRows(p + "/grains.csv") == s0.grains.size());
    CHECK(dataRows(p + "/stress.csv") == 3);  // specimen, band, outside
    CHECK(dataRows(p + "/rose.csv") == 200);
    CHECK(std::filesystem::file_size(p + "/grains.vtk") > 1000);
    for (const char* png : {"strain_map", "rotation_map", "profile_strain", "profile_rotation",
                            "rose_forces_band", "rose_forces_outside", "fabric_hemisphere"})
      CHECK(isPng(p + "/" + png + ".png"));
  }
  // The rose counts of the band and of the rest add up to the specimen's.
  const CsvTable rose = CsvTable::read(dir + "/pair_000_001/rose.csv");
  double specimen = 0, split = 0;
  for (std::size_t r = 0; r < rose.rows(); ++r) {
    specimen += rose.at(r, rose.column("specimen_contacts"));
    split += rose.at(r, rose.column("band_contacts")) + rose.at(r, rose.column("outside_contacts"));
  }
  CHECK(specimen == Approx(double(s1.contacts.size())));
  CHECK(split == Approx(specimen));
  // Nothing half-written is left behind.
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
}
