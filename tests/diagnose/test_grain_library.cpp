// A diagnosis simulates the grains the user has: generated spheres or irregular grains, grains
// generated to a Sand Atlas table's shape statistics, or the sand's own avatars.
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/shape/sand_atlas.h"
#include "avatar/vdb/shape/shape_statistics.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace avatar;
namespace fs = std::filesystem;

namespace {

fs::path freshFolder(const std::string& name) {
  const fs::path dir =
      fs::path(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") / ("avatar-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The diagnosis's four graded spheres (D50 3.4e-4 m, 8 voxels across), written as a specimen
// folder's avatars/a0.vdb ... a3.vdb.
std::vector<AvatarPtr> writeSpheres(const fs::path& specimen) {
  const std::vector<AvatarPtr> spheres = diagnosisGrains({"sphere", ""}, 4, 3.4e-4, 8.0, 2650.0);
  fs::create_directories(specimen / "avatars");
  for (std::size_t k = 0; k < spheres.size(); ++k)
    writeAvatarVdb((specimen / "avatars" / ("a" + std::to_string(k) + ".vdb")).string(),
                   *spheres[k]);
  return spheres;
}

TestCondition shortTest() {  // 100 kPa, loaded to 0.2 %: the run, not the loading, is compared
  TestCondition test;
  test.id = "T1";
  test.porosity0 = 0.40;
  test.cellPressure_Pa = 1e5;
  test.maxAxialStrain = 0.002;
  return test;
}

}  // namespace

TEST_CASE("given avatars: read in id order, fingerprinted by their content", "[diagnose]") {
  const fs::path dir = freshFolder("given-grains");
  const std::vector<AvatarPtr> spheres = writeSpheres(dir / "specimen");
  // A specimen folder (avatar image's) is read through its avatars/.
  const std::vector<AvatarPtr> given =
      diagnosisGrains({"given", (dir / "specimen").string()}, 99, 1.0, 1.0, 1.0);
  REQUIRE(given.size() == 4);  // all of the folder's, whatever count, size and density ask
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(given[k]->volume_m3() == spheres[k]->volume_m3());
    CHECK(given[k]->mass_kg() == spheres[k]->mass_kg());
    CHECK(given[k]->nodes().size() == spheres[k]->nodes().size());
  }
  // The fingerprint follows the files, not their folder.
  const GrainSource here{"given", (dir / "specimen").string()};
  fs::copy(dir / "specimen", dir / "moved", fs::copy_options::recursive);
  CHECK(grainSourceFingerprint(here).size() == 16);
  CHECK(grainSourceFingerprint(here) ==
        grainSourceFingerprint({"given", (dir / "moved" / "avatars").string()}));
  writeAvatarVdb((dir / "moved" / "avatars" / "a2.vdb").string(), *spheres[3]);
  CHECK(grainSourceFingerprint(here) !=
        grainSourceFingerprint({"given", (dir / "moved").string()}));
  CHECK(grainSourceFingerprint({"sphere", ""}).empty());
  // The report's note: what was simulated, the medians of the grains' statistics.
  const std::string note = grainLibraryNote(here, given, 3.4e-4, 8.0);
  CHECK_THAT(note, Catch::StartsWith("note: 4 distinct grains, the avatars of " + here.source));
  std::vector<double> flatness;
  for (const AvatarPtr& a : given) flatness.push_back(shapeStatistics(*a).flatness);
  std::ostringstream expected;
  expected << "; simulated medians: flatness " << median(flatness) << ", ";
  CHECK_THAT(note, Catch::Contains(expected.str()));
  CHECK(median(flatness) == Approx(1.0).margin(0.05));  // spheres, 7-9 voxels across
  CHECK(grainLibraryNote({"sphere", ""}, spheres, 3.4e-4, 8.0).empty());
  // A checkpoint records the grains by their fingerprint.
  DemSimulatorOptions so;
  so.shape = "given";
  so.grainSource = (dir / "specimen").string();
  CHECK_THAT(describe(so), Catch::Contains("grain_source " + grainSourceFingerprint(here)));

  CHECK_THROWS_WITH(diagnosisGrains({"given", (dir / "none").string()}, 4, 3.4e-4, 8, 2650),
                    Catch::Contains("none: no such avatar folder"));
  fs::create_directories(dir / "empty");
  CHECK_THROWS_WITH(diagnosisGrains({"given", (dir / "empty").string()}, 4, 3.4e-4, 8, 2650),
                    Catch::Contains("empty: no avatars"));
  CHECK_THROWS_WITH(diagnosisGrains({"cube", ""}, 4, 3.4e-4, 8, 2650),
                    Catch::Contains("sand (--sand-atlas)"));
  CHECK_THROWS_WITH(diagnosisGrains({"sand", ""}, 4, 3.4e-4, 8, 2650),
                    Catch::Contains("needs its Sand Atlas table"));
}

TEST_CASE("the sand's own avatars run as the generated grains they are", "[diagnose][slow]") {
  const fs::path dir = freshFolder("given-run");
  writeSpheres(dir);
  DemSimulatorOptions so;  // as the restore tests: one frictional packing, no ramp
  so.frictionSteps = {0.5, 0.5};
  so.porosityTolerance = 0.0;
  so.resettleSteps = 200;
  DemSimulator generated(so);
  DemSimulatorOptions go = so;
  go.shape = "given";
  go.grainSource = dir.string();
  go.contactMode = ContactMode::PerPair;  // the spheres' mode (given avatars default per node)
  DemSimulator given(go);
  // The same avatars to the bit (the .vdb round trip is exact): the same run to the bit.
  const TriaxialCurves a = generated(ModelSettings{}, shortTest(), 1);
  const TriaxialCurves b = given(ModelSettings{}, shortTest(), 1);
  REQUIRE(a.stressRatio.size() > 2);
  CHECK(b.stressRatio == a.stressRatio);
  CHECK(b.volumetricStrain == a.volumetricStrain);
  // particle_shape's generic irregular grains in place of the sand's own: refused, so that the
  // diagnosis reports the candidate as one this simulator cannot run.
  ModelSettings irregular;
  irregular.shape = "irregular";
  CHECK_THROWS_AS(given(irregular, shortTest(), 1), UnsupportedModel);
  CHECK_THROWS_WITH(given(irregular, shortTest(), 1), Catch::Contains("already the sand's"));
}

TEST_CASE("grains generated to a Sand Atlas table keep its form at the simulated resolution",
          "[diagnose][slow]") {
  // A flat, elongated sand (S/I 0.55-0.65, I/L 0.65-0.75): further from a sphere than the
  // atlas's sands, so that a library that lost the form would show it.
  const fs::path dir = freshFolder("atlas-grains");
  const std::string table = (dir / "flat-sand.csv").string();
  {
    std::ofstream out(table);
    out << "Particle ID,Volume (um3),Equivalent Diameter (um),Major Axis Length (um),"
           "Middle Axis Length (um),Minor Axis Length (um),True Sphericity (-),Convexity (-),"
           "Flatness (-),Elongation (-),Compactness (-)\n";
    for (int g = 0; g < 21; ++g) {
      const double t = double(g) / 20.0;  // 0 .. 1
      out << g + 1 << ",1e6,150,200,140,85," << 0.80 + 0.04 * t << "," << 0.92 + 0.02 * t << ","
          << 0.55 + 0.10 * t << "," << 0.75 - 0.10 * t << ",0.7\n";
    }
  }
  const std::vector<AvatarPtr> library = diagnosisGrains({"sand", table}, 8, 3.4e-4, 8.0, 2650.0);
  REQUIRE(library.size() == 8);
  std::vector<double> flatness, elongation, diameter;
  for (const AvatarPtr& a : library) {
    const ShapeStatistics s = shapeStatistics(*a);
    flatness.push_back(s.flatness);
    elongation.push_back(s.elongation);
    diameter.push_back(std::cbrt(6.0 * a->volume_m3() / M_PI));
  }
  // The form (the table's medians 0.60 and 0.70) within 10 % at 8 voxels across D50; the
  // grading as the spheres' (D50 (1 +- 0.18), so the median of eight about D50) within 10 %.
  CHECK(median(flatness) == Approx(0.60).epsilon(0.10));
  CHECK(median(elongation) == Approx(0.70).epsilon(0.10));
  CHECK(median(diameter) == Approx(3.4e-4).epsilon(0.10));
  CHECK(grainSourceFingerprint({"sand", table}).size() == 16);
}

TEST_CASE("a periodic cell too small for elongated grains is warned of before it packs",
          "[diagnose]") {
  // One needle-like avatar (semi-axes 12 x 3 x 3 voxels): a bounding radius 2.5 x its
  // volume-equivalent one.
  const fs::path dir = freshFolder("needles");
  AvatarOptions ao;
  ao.material.voxelSize_m = 3.4e-4 / 8.0;
  writeAvatarVdb((dir / "needle.vdb").string(), *makeEllipsoidAvatar({12.0, 3.0, 3.0}, ao));
  auto run = [&](std::size_t grains) {
    DemSimulatorOptions so;
    so.shape = "given";
    so.grainSource = dir.string();
    so.grains = grains;
    so.maxIsotropicSteps = 10;  // the run fails at once: the warning comes before it
    std::ostringstream progress;
    DemSimulator simulator(so, &progress);
    TestCondition test = shortTest();
    test.maxAxialStrain = 0.08;
    CHECK_THROWS_AS(simulator(ModelSettings{}, test, 1), std::runtime_error);
    return progress.str();
  };
  // 100 needles: a cell of about cbrt(100 x 452 / 0.7) x 0.92 = 37 voxels, under the 4 x 12.
  const std::string hundred = run(100);
  CHECK_THAT(hundred, Catch::Contains("warning: 100 grains make a periodic cell"));
  CHECK_THAT(hundred, Catch::Contains("(--grains)"));
  // 400: about 58 voxels, enough.
  CHECK_THAT(run(400), !Catch::Contains("warning"));
}
