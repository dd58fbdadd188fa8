#include "avatar/dem/diagnose/observations.h"

#include "avatar/dem/analysis/csv_table.h"
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/vdb/atomic_file.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace avatar {
namespace {

constexpr double kTiltFloor_rad = 0.01;
constexpr double kProfileFloor = 0.01;
constexpr double kRotationFloor_rad = 0.01;

// The q-quantile of values already sorted ascending (non-empty), linear between order statistics.
double sortedQuantile(const std::vector<double>& v, double q) {
  const double at = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
  const std::size_t below = std::size_t(std::floor(at));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (at - double(below)) * (v[above] - v[below]);
}

// The radius at fraction f of the profile's height range.
double radiusAt(const RadiusProfile& p, double f) {
  const double h = p.height_m.front() + f * (p.height_m.back() - p.height_m.front());
  return interpolateCurve(p.height_m, p.radius_m, h);
}

}  // namespace

RadiusProfile readRadiusProfile(const std::string& path) {
  const CsvTable table = CsvTable::read(path);
  auto column = [&](std::initializer_list<const char*> names, double& scale) {
    for (const char* name : names)
      for (const auto& [suffix, toMetres] :
           {std::pair<const char*, double>{"_m", 1.0}, {"_mm", 1e-3}})
        if (table.has(std::string(name) + suffix)) {
          scale = toMetres;
          return table.column(std::string(name) + suffix);
        }
    throwFileError(path, std::string("a radius profile needs the columns ") + *names.begin() +
                             "_m (or _mm) and radius_m (or radius_mm)");
  };
  double heightScale = 1.0, radiusScale = 1.0;
  const std::size_t height = column({"height", "z"}, heightScale);
  const std::size_t radius = column({"radius"}, radiusScale);
  if (table.rows() < 3)
    throwFileError(
        path, "a radius profile needs at least 3 heights; it has " + std::to_string(table.rows()));
  std::vector<std::size_t> order(table.rows());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return table.at(a, height) < table.at(b, height);
  });
  RadiusProfile p;
  for (std::size_t row : order) {
    const double h = table.at(row, height) * heightScale, r = table.at(row, radius) * radiusScale;
    if (!std::isfinite(h) || !(r > 0.0) || !std::isfinite(r))
      throwFileError(path + ":" + std::to_string(table.lineOf(row)),
                     "a height must be finite and a radius positive (metres, or _mm columns)");
    p.height_m.push_back(h);
    p.radius_m.push_back(r);
  }
  if (!(p.height_m.back() > p.height_m.front()))
    throwFileError(path, "the heights of a radius profile must span a range");
  return p;
}

std::vector<double> normalisedProfile(const RadiusProfile& p, std::size_t points) {
  if (p.size() < 2 || points < 2) return {};
  std::vector<double> r(points);
  for (std::size_t k = 0; k < points; ++k) r[k] = radiusAt(p, double(k) / double(points - 1));
  const double mean = std::accumulate(r.begin(), r.end(), 0.0) / double(points);
  for (double& x : r) x /= mean;
  return r;
}

double radiusBulging(const RadiusProfile& p) {
  if (p.size() < 2) return 0.0;
  // Means by the trapezoid rule on a fine grid of each part (exact enough for any profile
  // measured at a few dozen heights).
  auto meanOver = [&](double from, double to) {
    const int n = 200;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k)
      sum += (k == 0 || k == n ? 0.5 : 1.0) * radiusAt(p, from + (to - from) * k / n);
    return sum / n;
  };
  const double middle = meanOver(1.0 / 3.0, 2.0 / 3.0);
  const double ends = 0.5 * (meanOver(0.0, 1.0 / 6.0) + meanOver(5.0 / 6.0, 1.0));
  return middle / ends - 1.0;
}

double finalPlatenTilt(const TriaxialCurves& c, double start, double end, double fraction) {
  if (c.platenTilt_rad.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double from = end - fraction * (end - start);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.axialStrain[i] >= from && c.axialStrain[i] <= end) {
      sum += std::abs(c.platenTilt_rad[i]);
      ++n;
    }
  // No point in the last part (a sparse curve): the tilt where it ends.
  return n ? sum / n : std::abs(interpolateCurve(c.axialStrain, c.platenTilt_rad, end));
}

RadiusProfile meanProfile(const std::vector<RadiusProfile>& r) {
  RadiusProfile m;
  if (r.empty()) return m;
  for (const RadiusProfile& p : r)
    if (p.size() < 2) return m;
  const RadiusProfile& first = r.front();
  const double span = first.height_m.back() - first.height_m.front();
  for (double h : first.height_m) {
    const double f = (h - first.height_m.front()) / span;
    double sum = 0.0;
    for (const RadiusProfile& p : r) sum += radiusAt(p, f);
    m.height_m.push_back(h);
    m.radius_m.push_back(sum / double(r.size()));
  }
  return m;
}

double platenTiltError(const TriaxialCurves& m, const TriaxialCurves& s, double start, double end,
                       double gridStep) {
  if (m.platenTilt_rad.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0, lo = 1e300, hi = -1e300;
  int n = 0;
  for (double e = start; e <= end + 1e-12; e += gridStep, ++n) {
    const double measured = std::abs(interpolateCurve(m.axialStrain, m.platenTilt_rad, e));
    const double simulated = s.platenTilt_rad.empty()
                                 ? 0.0
                                 : std::abs(interpolateCurve(s.axialStrain, s.platenTilt_rad, e));
    sum += (simulated - measured) * (simulated - measured);
    lo = std::min(lo, measured);
    hi = std::max(hi, measured);
  }
  return std::sqrt(sum / n) / std::max(hi - lo, kTiltFloor_rad);
}

double radiusProfileError(const RadiusProfile& m, const RadiusProfile& s) {
  const std::vector<double> measured = normalisedProfile(m);
  if (measured.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> simulated = normalisedProfile(s);
  if (simulated.empty()) simulated.assign(measured.size(), 1.0);  // uniform
  double sum = 0.0;
  for (std::size_t k = 0; k < measured.size(); ++k)
    sum += (simulated[k] - measured[k]) * (simulated[k] - measured[k]);
  const auto [lo, hi] = std::minmax_element(measured.begin(), measured.end());
  return std::sqrt(sum / double(measured.size())) / std::max(*hi - *lo, kProfileFloor);
}

std::vector<double> readGrainRotations(const std::string& path) {
  const CsvTable table = CsvTable::read(path);
  std::size_t columns[3];
  const char* names[3] = {"rotx_rad", "roty_rad", "rotz_rad"};
  for (int a = 0; a < 3; ++a) {
    if (!table.has(names[a]))
      throwFileError(path, std::string("grain rotations need the columns rotx_rad, roty_rad, "
                                       "rotz_rad (avatar track's kinematics.csv); ") +
                               names[a] + " is missing");
    columns[a] = table.column(names[a]);
  }
  const bool hasConverged = table.has("converged");
  const std::size_t converged = hasConverged ? table.column("converged") : 0;
  std::vector<double> angle;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    if (hasConverged && table.at(row, converged) == 0.0) continue;
    const Eigen::Vector3d r(table.at(row, columns[0]), table.at(row, columns[1]),
                            table.at(row, columns[2]));
    if (!r.allFinite())
      throwFileError(path + ":" + std::to_string(table.lineOf(row)),
                     "a rotation that is not a finite number");
    angle.push_back(r.norm());
  }
  if (angle.size() < 5)
    throwFileError(path, "grain rotations of at least 5 tracked grains are needed; " +
                             std::to_string(angle.size()) + " converged");
  return angle;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(v.begin(), v.end());
  return sortedQuantile(v, q);
}

double grainRotationError(const std::vector<double>& measured,
                          const std::vector<double>& simulated) {
  if (measured.empty() || simulated.empty()) return std::numeric_limits<double>::quiet_NaN();
  // Each sorted once for its eleven quantiles (every calibration run's curve error reads them).
  std::vector<double> m = measured, s = simulated;
  std::sort(m.begin(), m.end());
  std::sort(s.begin(), s.end());
  double sum = 0.0;
  for (int decile = 1; decile <= 9; ++decile) {
    const double d = sortedQuantile(s, decile / 10.0) - sortedQuantile(m, decile / 10.0);
    sum += d * d;
  }
  const double range = sortedQuantile(m, 0.9) - sortedQuantile(m, 0.1);
  return std::sqrt(sum / 9.0) / std::max(range, kRotationFloor_rad);
}

}  // namespace avatar
