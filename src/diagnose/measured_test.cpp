#include "avatar/dem/diagnose/measured_test.h"

#include "avatar/dem/analysis/csv_table.h"
#include "avatar/dem/analysis/station.h"
#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

namespace avatar {
namespace {

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// sigma1 / sigma3 from q and p: sigma1 = p + 2q/3, sigma3 = p - q/3.
double ratioOf(double q, double p) { return (p + 2.0 * q / 3.0) / (p - q / 3.0); }

// Rows sorted by axial strain (a stable sort keeps the order of equal strains).
void sortByStrain(TriaxialCurves& c) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return c.axialStrain[a] < c.axialStrain[b];
  });
  auto permute = [&](std::vector<double>& v) {
    std::vector<double> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
  };
  permute(c.axialStrain);
  permute(c.volumetricStrain);
  permute(c.stressRatio);
  permute(c.q_Pa);
  permute(c.p_Pa);
  if (!c.platenTilt_rad.empty()) permute(c.platenTilt_rad);
}

}  // namespace

void checkCurves(const TriaxialCurves& c, const std::string& what) {
  if (c.size() < 10)
    throw std::runtime_error(what + ": " + std::to_string(c.size()) +
                             " points; a test needs at least 10 to read its features from");
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double values[] = {c.axialStrain[i], c.volumetricStrain[i], c.stressRatio[i], c.q_Pa[i],
                             c.p_Pa[i]};
    for (double v : values)
      if (!std::isfinite(v))
        throw std::runtime_error(what + ": point " + std::to_string(i + 1) +
                                 " has a value that is not a finite number");
    if (!c.platenTilt_rad.empty() && !std::isfinite(c.platenTilt_rad.at(i)))
      throw std::runtime_error(what + ": point " + std::to_string(i + 1) +
                               " has a platen tilt that is not a finite number");
    if (!(c.p_Pa[i] > 0.0) || !(c.stressRatio[i] > 0.0))
      throw std::runtime_error(what + ": point " + std::to_string(i + 1) +
                               " has a non-positive mean stress or stress ratio");
  }
  if (!(c.axialStrain.back() > c.axialStrain.front()))
    throw std::runtime_error(what + ": the axial strain never grows");
  if (c.axialStrain.back() > 1.0)
    throw std::runtime_error(what + ": axial strain " + std::to_string(c.axialStrain.back()) +
                             " > 1: strains are fractions here (percent columns end in _pct)");
}

MeasuredTest readKfsdbTest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the test file");
  std::string names, units, text;
  std::getline(in, names);
  std::getline(in, units);
  // The units line, in column order; the database's header says [%] for the void ratio, which
  // is a plain number (its README notes this).
  std::istringstream u(units);
  std::vector<std::string> unit;
  for (std::string w; u >> w;) unit.push_back(w);
  const char* expected[] = {"[%]", "[%]", "[%]", "[%]", nullptr, "[kPa]", "[kPa]", "[-]"};
  const char* column[] = {"eps1", "epsv", "eps3", "epsq", "void ratio", "q", "p", "eta"};
  if (unit.size() != 8)
    throwFileError(path,
                   "line 2 should hold the 8 units of a KFSDB file ([%] x4, void ratio, "
                   "[kPa] x2, [-]); found " +
                       std::to_string(unit.size()));
  for (int k = 0; k < 8; ++k)
    if (expected[k] && unit[std::size_t(k)] != expected[k])
      throwFileError(path, std::string("column ") + column[k] + " is in " + unit[std::size_t(k)] +
                               ", expected " + expected[k]);
  MeasuredTest t;
  t.id = stem(path);
  t.path = path;
  std::vector<double> sigma3;
  int line = 2;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream row(text);
    std::vector<double> v;
    for (double x; row >> x;) v.push_back(x);
    if (v.empty() && text.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (v.size() != 8 || !row.eof())
      throwFileError(path + ":" + std::to_string(line),
                     "a row needs 8 numbers (eps1 epsv eps3 epsq e q p eta)");
    if (t.curves.size() == 0) t.voidRatio0 = v[4];
    const double q = v[5] * 1e3, p = v[6] * 1e3;
    t.curves.axialStrain.push_back(v[0] / 100.0);
    t.curves.volumetricStrain.push_back(-v[1] / 100.0);  // the file's contraction positive
    t.curves.q_Pa.push_back(q);
    t.curves.p_Pa.push_back(p);
    t.curves.stressRatio.push_back(ratioOf(q, p));
    sigma3.push_back(p - q / 3.0);
  }
  checkCurves(t.curves, path);
  sortByStrain(t.curves);
  t.porosity0 = t.voidRatio0 / (1.0 + t.voidRatio0);
  t.cellPressure_Pa = median(sigma3);
  if (!(t.voidRatio0 > 0.0)) throwFileError(path, "the first row's void ratio is not positive");
  return t;
}

MeasuredTest readMeasuredCsv(const std::string& path) {
  const CsvTable table = CsvTable::read(path);
  MeasuredTest t;
  t.id = stem(path);
  t.path = path;
  auto column = [&](const std::string& fraction, double& scale) -> std::size_t {
    scale = 1.0;
    if (table.has(fraction)) return table.column(fraction);
    if (table.has(fraction + "_pct")) {
      scale = 0.01;
      return table.column(fraction + "_pct");
    }
    return table.column(fraction);  // throws naming the missing column
  };
  double axialScale = 1.0, volumetricScale = 1.0, volumetricSign = 1.0;
  const std::size_t axial = column("axial_strain", axialScale);
  std::size_t volumetric;
  if (!table.has("volumetric_strain") && !table.has("volumetric_strain_pct") &&
      (table.has("volumetric_strain_compression") ||
       table.has("volumetric_strain_compression_pct"))) {
    volumetric = column("volumetric_strain_compression", volumetricScale);
    volumetricSign = -1.0;
  } else {
    volumetric = column("volumetric_strain", volumetricScale);
  }
  auto stress = [&](const std::string& name, std::size_t& col, double& scale) {
    if (table.has(name + "_Pa")) {
      col = table.column(name + "_Pa");
      scale = 1.0;
      return true;
    }
    if (table.has(name + "_kPa")) {
      col = table.column(name + "_kPa");
      scale = 1e3;
      return true;
    }
    return false;
  };
  std::size_t qCol = 0, pCol = 0, sCol = 0;
  double qScale = 1.0, pScale = 1.0, sScale = 1.0;
  const bool qp = stress("q", qCol, qScale) && stress("p", pCol, pScale);
  double cell = stationMetadata(path, "cell_pressure_Pa");
  if (!qp) {
    if (!table.has("stress_ratio"))
      throwFileError(path,
                     "give q_Pa and p_Pa (or q_kPa, p_kPa), or stress_ratio with "
                     "sigma3_Pa or '# cell_pressure_Pa=' metadata");
    const bool sigma3 = stress("sigma3", sCol, sScale);
    if (!sigma3 && !std::isfinite(cell))
      throwFileError(path,
                     "stress_ratio alone needs the cell pressure: a sigma3_Pa column or "
                     "'# cell_pressure_Pa=X' before the header");
    const std::size_t r = table.column("stress_ratio");
    for (std::size_t i = 0; i < table.rows(); ++i) {
      const double s3 = sigma3 ? table.at(i, sCol) * sScale : cell;
      const double s1 = table.at(i, r) * s3;
      t.curves.q_Pa.push_back(s1 - s3);
      t.curves.p_Pa.push_back((s1 + 2.0 * s3) / 3.0);
    }
  } else {
    for (std::size_t i = 0; i < table.rows(); ++i) {
      t.curves.q_Pa.push_back(table.at(i, qCol) * qScale);
      t.curves.p_Pa.push_back(table.at(i, pCol) * pScale);
    }
  }
  std::vector<double> sigma3;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    t.curves.axialStrain.push_back(table.at(i, axial) * axialScale);
    t.curves.volumetricStrain.push_back(volumetricSign * table.at(i, volumetric) * volumetricScale);
    t.curves.stressRatio.push_back(ratioOf(t.curves.q_Pa[i], t.curves.p_Pa[i]));
    sigma3.push_back(t.curves.p_Pa[i] - t.curves.q_Pa[i] / 3.0);
  }
  // The platen's tilt, where it was measured: its magnitude (the direction is the specimen's).
  for (const auto& [name, toRad] : {std::pair<const char*, double>{"platen_tilt_rad", 1.0},
                                    {"platen_tilt_deg", M_PI / 180.0}}) {
    if (!table.has(name)) continue;
    if (!t.curves.platenTilt_rad.empty())
      throwFileError(path, "give the platen tilt once: platen_tilt_rad or platen_tilt_deg");
    for (std::size_t i = 0; i < table.rows(); ++i)
      t.curves.platenTilt_rad.push_back(std::abs(table.at(i, table.column(name)) * toRad));
  }
  checkCurves(t.curves, path);
  sortByStrain(t.curves);
  t.cellPressure_Pa = std::isfinite(cell) ? cell : median(sigma3);
  const double e0 = stationMetadata(path, "void_ratio0"), n0 = stationMetadata(path, "porosity0");
  if (std::isfinite(e0)) {
    t.voidRatio0 = e0;
    t.porosity0 = e0 / (1.0 + e0);
  } else if (std::isfinite(n0)) {
    t.porosity0 = n0;
    t.voidRatio0 = n0 / (1.0 - n0);
  } else {
    throwFileError(path,
                   "the initial state is missing: '# void_ratio0=X' or '# porosity0=X' "
                   "before the header");
  }
  if (!(t.porosity0 > 0.0 && t.porosity0 < 1.0))
    throwFileError(path, "porosity0 must lie in (0, 1); got " + std::to_string(t.porosity0));
  if (!(t.cellPressure_Pa > 0.0)) throwFileError(path, "the cell pressure must be positive (Pa)");
  return t;
}

MeasuredTest readMeasuredTest(const std::string& path) {
  return std::filesystem::path(path).extension() == ".dat" ? readKfsdbTest(path)
                                                           : readMeasuredCsv(path);
}

TriaxialCurves curvesOf(const std::vector<TriaxialPoint>& points) {
  TriaxialCurves c;
  for (const TriaxialPoint& p : points) {
    c.axialStrain.push_back(p.axialStrain);
    c.volumetricStrain.push_back(p.volumetricStrain);
    c.stressRatio.push_back(p.stressRatio);
    c.q_Pa.push_back(p.q_Pa);
    c.p_Pa.push_back(p.p_Pa);
    c.platenTilt_rad.push_back(std::abs(p.platenTilt_rad));
  }
  return c;
}

MeasuredTest simulatedMeasurement(const std::string& id, double porosity0, double cellPressure_Pa,
                                  TriaxialCurves curves, uint32_t noiseSeed, double ratioNoise,
                                  double volumeNoise) {
  MeasuredTest t;
  t.id = id;
  t.porosity0 = porosity0;
  t.voidRatio0 = porosity0 / (1.0 - porosity0);
  t.cellPressure_Pa = cellPressure_Pa;
  t.curves = std::move(curves);
  std::mt19937 rng(noiseSeed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < t.curves.size(); ++i) {
    t.curves.stressRatio[i] += ratioNoise * noise(rng);
    t.curves.volumetricStrain[i] += volumeNoise * noise(rng);
  }
  return t;
}

}  // namespace avatar
