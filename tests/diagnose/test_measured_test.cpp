// Measured tests read into SI and this tool's conventions: a KFSDB .dat written here from known
// values, the real database when present ([data]), a CSV in other units, and bad files refused
// naming the file and the field.
#include "../data_paths.h"
#include "../test_helpers.h"
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/measured_test.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace avatar;

namespace {

// A KFSDB-style file: sigma3 = 100 kPa, q rising linearly, contraction then dilation.
std::string writeDat(const std::string& dir, const std::string& units) {
  const std::string path = dir + "/TMD99.dat";
  std::ofstream out(path);
  out << "eps1        epsv      eps3             epsq       Void ratio    q           p  eta = "
         "q/p\n"
      << units << "\n\n";
  for (int i = 0; i < 40; ++i) {
    const double eps1 = 0.5 * i, epsv = 0.1 * i - 0.004 * i * i, q = 10.0 * i, p = 100 + q / 3;
    out << eps1 << "\t" << epsv << "\t" << (epsv - eps1) / 2 << "\t" << eps1 << "\t"
        << 0.8 - 0.001 * i << "\t" << q << "\t" << p << "\t" << q / p << "\n";
  }
  return path;
}

const char* kUnits =
    "[%]         [%]       [%]              [%]        [%]           [kPa]  [kPa]  [-]";

}  // namespace

TEST_CASE("KFSDB test file read into SI and dilation-positive strains", "[diagnose]") {
  const std::string dir = test::tempFolder("kfsdb");
  const MeasuredTest t = readKfsdbTest(writeDat(dir, kUnits));
  CHECK(t.id == "TMD99");
  REQUIRE(t.curves.size() == 40);
  CHECK(t.voidRatio0 == Approx(0.8));
  CHECK(t.porosity0 == Approx(0.8 / 1.8));
  CHECK(t.cellPressure_Pa == Approx(1e5).epsilon(1e-9));
  CHECK(t.curves.axialStrain[10] == Approx(0.05));
  CHECK(t.curves.volumetricStrain[10] == Approx(-(1.0 - 0.4) / 100));  // contraction -> negative
  CHECK(t.curves.q_Pa[10] == Approx(1e5));
  CHECK(t.curves.stressRatio[10] == Approx(2.0));  // sigma1 = 200 kPa on 100 kPa

  // Other units, a short row, too few points: refused naming the file and what is wrong.
  const std::string wrong = writeDat(dir, "[%] [%] [%] [%] [-] [MPa] [kPa] [-]");
  CHECK_THROWS_WITH(readKfsdbTest(wrong), Catch::Contains("TMD99.dat") &&
                                              Catch::Contains("column q") &&
                                              Catch::Contains("[MPa]"));
  {
    std::ofstream out(dir + "/short.dat");
    out << "eps1 epsv eps3 epsq e q p eta\n" << kUnits << "\n\n0 0 0 0 0.8 1 100\n";
  }
  CHECK_THROWS_WITH(readKfsdbTest(dir + "/short.dat"),
                    Catch::Contains("short.dat:4") && Catch::Contains("8 numbers"));
  {
    std::ofstream out(dir + "/few.dat");
    out << "eps1 epsv eps3 epsq e q p eta\n" << kUnits << "\n\n";
    for (int i = 0; i < 5; ++i) out << i << " 0 0 0 0.8 " << 10 * i << " 100 0.1\n";
  }
  CHECK_THROWS_WITH(readKfsdbTest(dir + "/few.dat"), Catch::Contains("at least 10"));
}

TEST_CASE("measured CSV in kPa and percent, with its initial state", "[diagnose]") {
  const std::string dir = test::tempFolder("measured-csv");
  const std::string path = dir + "/dense.csv";
  {
    std::ofstream out(path);
    out << "# porosity0=0.36\naxial_strain_pct,volumetric_strain_compression_pct,q_kPa,p_kPa\n";
    for (int i = 0; i < 30; ++i)
      out << 0.5 * i << "," << -0.1 * i << "," << 5.0 * i << "," << 50 + 5.0 * i / 3 << "\n";
  }
  const MeasuredTest t = readMeasuredCsv(path);
  CHECK(t.id == "dense");
  CHECK(t.porosity0 == Approx(0.36));
  CHECK(t.voidRatio0 == Approx(0.36 / 0.64));
  CHECK(t.cellPressure_Pa == Approx(5e4));
  CHECK(t.curves.axialStrain[4] == Approx(0.02));
  CHECK(t.curves.volumetricStrain[4] == Approx(0.004));  // 0.4 % compression given as -0.4
  CHECK(t.curves.stressRatio[4] == Approx(1.4));

  // Stress ratio alone needs the cell pressure; the initial state is required.
  const std::string ratio = dir + "/ratio.csv";
  {
    std::ofstream out(ratio);
    out << "# void_ratio0=0.7\naxial_strain,volumetric_strain,stress_ratio\n";
    for (int i = 0; i < 12; ++i) out << 0.01 * i << ",0," << 1 + 0.1 * i << "\n";
  }
  CHECK_THROWS_WITH(readMeasuredCsv(ratio),
                    Catch::Contains("ratio.csv") && Catch::Contains("cell_pressure_Pa"));
  const std::string percent = dir + "/percent.csv";
  {
    std::ofstream out(percent);
    out << "# porosity0=0.4\n# cell_pressure_Pa=1e5\naxial_strain,volumetric_strain,stress_ratio\n";
    for (int i = 0; i < 12; ++i) out << 2.0 * i << ",0," << 1 + 0.1 * i << "\n";
  }
  CHECK_THROWS_WITH(readMeasuredCsv(percent),
                    Catch::Contains("percent.csv") && Catch::Contains("fractions"));
  const std::string stateless = dir + "/stateless.csv";
  {
    std::ofstream out(stateless);
    out << "axial_strain,volumetric_strain,q_Pa,p_Pa\n";
    for (int i = 0; i < 12; ++i) out << 0.01 * i << ",0," << 1e3 * i << "," << 1e5 << "\n";
  }
  CHECK_THROWS_WITH(readMeasuredCsv(stateless), Catch::Contains("porosity0"));
}

TEST_CASE("the Karlsruhe fine sand tests against their published summary", "[diagnose][data]") {
  const std::filesystem::path dir =
      std::filesystem::path(test::measuredDataFolder()) / "kfsdb-drained";
  if (!std::filesystem::exists(dir / "summary.csv")) {
    WARN("skipped: no KFSDB data at " << dir.string() << " (set AVATAR_MEASURED_DATA)");
    return;
  }
  // summary.csv: test, e0, eta_peak, eps1_at_peak_pct, epsv_end_pct for three of the tests.
  struct Row {
    const char* id;
    double e0, etaPeak, epsvEndPct;
  };
  const Row rows[] = {{"TMD1", 0.9961, 1.369, 0.55},
                      {"TMD12", 0.8168, 1.562, -6.90},
                      {"TMD23", 0.7065, 1.749, -10.73}};
  for (const Row& r : rows) {
    const MeasuredTest t = readKfsdbTest((dir / (std::string(r.id) + ".dat")).string());
    const CurveFeatures f = curveFeatures(t.curves);
    const double ratio = (3 + 2 * r.etaPeak) / (3 - r.etaPeak);  // sigma1/sigma3 from q/p
    INFO(r.id << ": peak ratio " << f.peakStressRatio << " vs " << ratio << ", final eps_v "
              << f.finalVolumetricStrain);
    CHECK(t.voidRatio0 == Approx(r.e0).margin(1e-4));
    CHECK(f.peakStressRatio == Approx(ratio).epsilon(0.02));  // smoothed against the raw peak
    CHECK(f.peakStressRatio <= ratio * 1.001);
    CHECK(f.finalVolumetricStrain == Approx(-r.epsvEndPct / 100).margin(0.002));
  }
}
