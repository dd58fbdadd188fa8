// Kinematics from stations: the best-fit strain recovers an imposed affine field exactly, the
// rotations recovered equal the imposed ones, and a station pair given as DEM state files or as
// an imaging grain table plus a tracking table gives the same analysis.
#include "../test_helpers.h"
#include "analysis_fixtures.h"
#include "avatar/dem/analysis/best_fit_strain.h"
#include "avatar/dem/analysis/grain_increments.h"
#include "avatar/dem/analysis/station_pair_analysis.h"
#include "avatar/dem/state_io.h"

#include <tbb/global_control.h>
#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("best-fit strain recovers an affine displacement field to rounding", "[analysis]") {
  std::mt19937 rng(11);
  const double d = 3.4e-4;
  const Station s0 = test::latticeStation(8, d, rng);
  Eigen::Matrix3d a;
  a << 0.010, -0.004, 0.002,  //
      0.003, -0.020, 0.006,   //
      -0.001, 0.005, 0.015;
  const Eigen::Vector3d b(1e-5, -2e-5, 3e-6);
  const Station s1 = test::moved(
      s0, [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return a * x + b; },
      [](const Eigen::Vector3d&) -> Eigen::Vector3d { return Eigen::Vector3d::Zero(); });
  const Increments inc = grainIncrements(s0, s1);
  REQUIRE(inc.grains.size() == s0.grains.size());
  const Eigen::Matrix3d eps = 0.5 * (a + a.transpose());
  std::size_t valid = 0;
  for (const GrainIncrement& g : inc.grains) {
    if (!g.strainValid) continue;
    ++valid;
    // Rounding: positions ~3e-3 m, displacements ~3e-5 m, so 1e-10 of the strain scale.
    CHECK((g.strain - eps).norm() < 1e-10);
  }
  CHECK(valid == inc.grains.size());  // every neighbourhood of a jittered lattice spans 3-D
  const Eigen::Matrix3d dev = eps - eps.trace() / 3 * Eigen::Matrix3d::Identity();
  CHECK(inc.grains[0].deviatoricStrain == Approx(std::sqrt(2.0 / 3.0) * dev.norm()).epsilon(1e-9));
  // Closed form of the invariant for simple shear gamma: eps_s = gamma / sqrt(3).
  Eigen::Matrix3d shear = Eigen::Matrix3d::Zero();
  shear(0, 2) = shear(2, 0) = 0.5 * 0.1;
  CHECK(deviatoricStrainInvariant(shear) == Approx(0.1 / std::sqrt(3.0)).epsilon(1e-12));
}

TEST_CASE("a flat neighbourhood gives no strain instead of a huge one", "[analysis]") {
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  const std::vector<Eigen::Vector3d> u(5, Eigen::Vector3d(0, 0, 1e-3));
  const BestFitStrain fit = bestFitStrain(x, u, {0, 1, 2, 3, 4});
  CHECK_FALSE(fit.valid);
}

TEST_CASE("rotations recovered from imposed orientation changes", "[analysis]") {
  std::mt19937 rng(5);
  const Station s0 = test::latticeStation(5, 1e-3, rng);
  // A rotation vector that varies over the specimen, up to 2.5 rad (beyond pi/2, below pi).
  auto w = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return Eigen::Vector3d(0.3 + 400 * x.x(), -0.2 + 300 * x.y(), 0.1 + 500 * x.z());
  };
  const Station s1 = test::moved(
      s0, [](const Eigen::Vector3d&) -> Eigen::Vector3d { return Eigen::Vector3d(1e-4, 0, 0); }, w);
  const std::vector<GrainIncrement> r = grainRotations(s0, s1);
  REQUIRE(r.size() == s0.grains.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Eigen::Vector3d imposed = w(s0.grains[i].centroid_m);
    CHECK((r[i].rotation_rad - imposed).norm() < 1e-9);
    CHECK(r[i].rotationAngle_rad == Approx(imposed.norm()).epsilon(1e-12));
    CHECK((r[i].displacement_m - Eigen::Vector3d(1e-4, 0, 0)).norm() < 1e-15);
  }
  // Cumulative = the composition of increments: from s0 to s2 through s1.
  auto w2 = [](const Eigen::Vector3d&) -> Eigen::Vector3d { return Eigen::Vector3d(0, 0.4, 0); };
  const Station s2 = test::moved(
      s1, [](const Eigen::Vector3d&) -> Eigen::Vector3d { return Eigen::Vector3d::Zero(); }, w2);
  const std::vector<GrainIncrement> total = grainRotations(s0, s2);
  const Eigen::AngleAxisd composed(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(w(s0.grains[3].centroid_m).norm(),
                                                     w(s0.grains[3].centroid_m).normalized()));
  CHECK((total[3].rotation_rad - composed.angle() * composed.axis()).norm() < 1e-9);
}

TEST_CASE("the same kinematics from DEM state files and from an imaging tracking table agree",
          "[analysis]") {
  std::mt19937 rng(21);
  const double d = 3.4e-4;
  Station s0 = test::latticeStation(7, d, rng);
  // DEM state files number grains by line: renumber the synthetic station to match.
  for (std::size_t i = 0; i < s0.grains.size(); ++i) s0.grains[i].id = static_cast<int64_t>(i);
  std::normal_distribution<double> noise(0.0, 0.02 * d);
  const Station s1 = test::moved(
      s0,
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        return Eigen::Vector3d(0.05 * x.z() + noise(rng), noise(rng), -0.01 * x.z() + noise(rng));
      },
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        return Eigen::Vector3d(0, 20 * x.z() * (1 + noise(rng) / d), 0);
      });
  const std::string dir = test::tempFolder("analysis-sources");
  GrainState st0, st1;
  for (const Station* s : {static_cast<const Station*>(&s0), &s1})
    for (const GrainPose& g : s->grains)
      (s == &s0 ? st0 : st1).grains.push_back({"sand", g.centroid_m, g.orientation});
  writeGrainState(dir + "/s0.state", st0);
  writeGrainState(dir + "/s1.state", st1);
  writeStation(dir + "/grains0.csv", s0);
  writeTracking(dir + "/track01.csv", s0, s1);

  const Station dem0 = readStation(dir + "/s0.state"), dem1 = readStation(dir + "/s1.state");
  const Station img0 = readStation(dir + "/grains0.csv");
  const Station img1 = applyTracking(img0, dir + "/track01.csv");
  const PairAnalysis a = analyzeStationPair(dem0, dem1, {});
  const PairAnalysis b = analyzeStationPair(img0, img1, {});
  REQUIRE(a.increments.grains.size() == b.increments.grains.size());
  // The tracking table stores differences (one rounding) and the rotation as a vector: agreement
  // to 1e-9 of each quantity's scale is "identical" up to that round trip.
  for (std::size_t i = 0; i < a.increments.grains.size(); ++i) {
    const GrainIncrement &ga = a.increments.grains[i], &gb = b.increments.grains[i];
    CHECK(ga.id == gb.id);
    CHECK((ga.displacement_m - gb.displacement_m).norm() < 1e-9 * d);
    CHECK((ga.rotation_rad - gb.rotation_rad).norm() < 1e-9);
    CHECK(ga.strainValid == gb.strainValid);
    if (ga.strainValid) CHECK((ga.strain - gb.strain).norm() < 1e-8);
  }
  CHECK(a.bandFromStrain.inclination_deg == Approx(b.bandFromStrain.inclination_deg).margin(1e-6));
  CHECK(a.bandThickness_m == Approx(b.bandThickness_m).margin(1e-9));
}

TEST_CASE("the analysis is the same on 1 and 2 threads", "[analysis]") {
  std::mt19937 rng(2);
  const Station s0 = test::latticeStation(12, 1e-3, rng);
  std::normal_distribution<double> noise(0.0, 2e-5);
  const Station s1 = test::moved(
      s0,
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        return Eigen::Vector3d(0.02 * x.z() + noise(rng), noise(rng), noise(rng));
      },
      [&](const Eigen::Vector3d&) -> Eigen::Vector3d {
        return Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 100;
      });
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return analyzeStationPair(s0, s1, {});
  };
  const PairAnalysis one = run(1), two = run(2);
  for (std::size_t i = 0; i < one.increments.grains.size(); ++i)
    CHECK(one.increments.grains[i].strain == two.increments.grains[i].strain);  // bit-identical
  CHECK(one.bandFromStrain.normal == two.bandFromStrain.normal);
  CHECK(one.bandThickness_m == two.bandThickness_m);
}
