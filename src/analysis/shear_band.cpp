#include "avatar/dem/analysis/shear_band.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace avatar {
namespace {

constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Two lateral axes completing the loading axis to a right-handed frame.
void lateralAxes(const Eigen::Vector3d& axis, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a = axis.normalized();
  e1 = Eigen::Vector3d::UnitX() - a.x() * a;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - a.y() * a;
  e1.normalize();
  e2 = a.cross(e1);
}

}  // namespace

std::vector<bool> flagOutliers(const std::vector<double>& value, const std::vector<bool>& usable,
                               double sigmas) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (usable[i] && std::isfinite(value[i])) {
      sum += value[i];
      ++n;
    }
  std::vector<bool> flagged(value.size(), false);
  if (n < 2) return flagged;
  const double mean = sum / n;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (usable[i] && std::isfinite(value[i])) sum2 += (value[i] - mean) * (value[i] - mean);
  const double threshold = mean + sigmas * std::sqrt(sum2 / (n - 1));
  for (std::size_t i = 0; i < value.size(); ++i)
    flagged[i] = usable[i] && std::isfinite(value[i]) && value[i] > threshold;
  return flagged;
}

void bandAngles(const Eigen::Vector3d& normal, const Eigen::Vector3d& loadingAxis,
                double& inclination_deg, double& orientation_deg) {
  const Eigen::Vector3d a = loadingAxis.normalized();
  Eigen::Vector3d n = normal.normalized();
  if (n.dot(a) < 0) n = -n;
  inclination_deg = std::acos(std::clamp(n.dot(a), -1.0, 1.0)) * 180.0 / kPi;
  Eigen::Vector3d e1, e2;
  lateralAxes(a, e1, e2);
  orientation_deg = std::atan2(n.dot(e2), n.dot(e1)) * 180.0 / kPi;
  if (orientation_deg < 0) orientation_deg += 360.0;
}

namespace {

// Plane through the selected points: centroid and the covariance's smallest eigenvector.
bool planeThrough(const std::vector<Eigen::Vector3d>& x, const std::vector<bool>& use,
                  Eigen::Vector3d& point, Eigen::Vector3d& normal, std::size_t& n, double& rms) {
  point.setZero();
  n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) {
      point += x[i];
      ++n;
    }
  if (n < 3) return false;
  point /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) cov += (x[i] - point) * (x[i] - point).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  normal = eig.eigenvectors().col(0);
  rms = std::sqrt(std::max(eig.eigenvalues()(0), 0.0) / n);
  return true;
}

}  // namespace

BandPlane fitBandPlane(const std::vector<Eigen::Vector3d>& positions_m,
                       const std::vector<bool>& flagged, const Eigen::Vector3d& loadingAxis) {
  BandPlane band;
  std::vector<bool> keep = flagged;
  Eigen::Vector3d point, normal;
  std::size_t n = 0;
  double rms = 0.0;
  // 1. Drop flagged grains far from the plane (scattered outliers away from the band).
  for (int iteration = 0; iteration < 6; ++iteration) {
    if (!planeThrough(positions_m, keep, point, normal, n, rms)) return BandPlane{};
    std::vector<double> distance;
    for (std::size_t i = 0; i < positions_m.size(); ++i)
      if (keep[i]) distance.push_back(std::abs(normal.dot(positions_m[i] - point)));
    const double limit = 3.0 * 1.4826 * median(distance);  // 3 robust standard deviations
    std::size_t dropped = 0;
    for (std::size_t i = 0; i < positions_m.size(); ++i)
      if (keep[i] && std::abs(normal.dot(positions_m[i] - point)) > limit) {
        keep[i] = false;
        ++dropped;
      }
    if (dropped == 0) break;
  }
  band.grains = n;
  // 2. A band of finite thickness ends where the specimen's boundary cuts it, obliquely: there
  // one side of the slab is missing, which tilts a plane fitted to the whole patch (by a few
  // degrees for a 10 D50 band in a triaxial specimen). Refit on the patch's inner part only
  // (in-plane Mahalanobis radius below 0.75 of a uniform patch's edge), where the slab is whole.
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
    for (std::size_t i = 0; i < positions_m.size(); ++i)
      if (keep[i]) {
        const Eigen::Vector2d p(e1.dot(positions_m[i] - point), e2.dot(positions_m[i] - point));
        c += p * p.transpose();
      }
    c /= static_cast<double>(n);
    const Eigen::Matrix2d inverse = c.inverse();
    std::vector<bool> inner(positions_m.size(), false);
    for (std::size_t i = 0; i < positions_m.size(); ++i)
      if (keep[i]) {
        const Eigen::Vector2d p(e1.dot(positions_m[i] - point), e2.dot(positions_m[i] - point));
        inner[i] = p.dot(inverse * p) < 2.25;  // a uniform disk's edge is at 4
      }
    Eigen::Vector3d innerPoint, innerNormal;
    std::size_t innerCount = 0;
    double innerRms = 0.0;
    if (!c.allFinite() ||
        !planeThrough(positions_m, inner, innerPoint, innerNormal, innerCount, innerRms) ||
        innerCount < 10)
      break;
    normal = innerNormal;
    point = innerPoint;
    rms = innerRms;
  }
  band.found = true;
  band.point_m = point;
  band.normal = normal.dot(loadingAxis) < 0 ? Eigen::Vector3d(-normal) : normal;
  band.rmsDistance_m = rms;
  bandAngles(band.normal, loadingAxis, band.inclination_deg, band.orientation_deg);
  return band;
}

BandProfile bandProfile(const std::vector<GrainIncrement>& grains, const BandPlane& band,
                        double binWidth_m) {
  BandProfile p;
  if (!band.found || grains.empty() || !(binWidth_m > 0)) return p;
  double lo = 0.0, hi = 0.0;
  for (const GrainIncrement& g : grains) {
    const double d = band.normal.dot(g.position_m - band.point_m);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  // Bins symmetric about the plane: bin 0 is centred on it.
  const int below = static_cast<int>(std::ceil(-lo / binWidth_m - 0.5));
  const int above = static_cast<int>(std::ceil(hi / binWidth_m - 0.5));
  const int bins = below + above + 1;
  std::vector<double> strain(bins, 0.0), rotation(bins, 0.0);
  std::vector<std::size_t> count(bins, 0), strainCount(bins, 0);
  for (const GrainIncrement& g : grains) {
    const double d = band.normal.dot(g.position_m - band.point_m);
    const int b = std::clamp(static_cast<int>(std::lround(d / binWidth_m)) + below, 0, bins - 1);
    ++count[b];
    rotation[b] += g.rotationAngle_rad;
    if (g.strainValid && !g.onHull) {
      strain[b] += g.deviatoricStrain;
      ++strainCount[b];
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int b = 0; b < bins; ++b) {
    p.distance_m.push_back((b - below) * binWidth_m);
    p.meanStrain.push_back(strainCount[b] ? strain[b] / strainCount[b] : nan);
    p.meanRotation_rad.push_back(count[b] ? rotation[b] / count[b] : nan);
    p.grains.push_back(count[b]);
  }
  return p;
}

double profileWidth_m(const std::vector<double>& distance_m, const std::vector<double>& value) {
  std::vector<double> finite;
  std::size_t peak = value.size();
  for (std::size_t i = 0; i < value.size(); ++i)
    if (std::isfinite(value[i])) {
      finite.push_back(value[i]);
      if (peak == value.size() || value[i] > value[peak]) peak = i;
    }
  if (finite.size() < 3) return 0.0;
  const double base = median(finite);
  const double half = base + 0.5 * (value[peak] - base);
  if (!(value[peak] > base)) return 0.0;
  // Walk out from the peak to the first bins below half height (empty bins are skipped).
  auto crossing = [&](int step) {
    std::size_t inside = peak;
    for (long j = static_cast<long>(peak) + step; j >= 0 && j < static_cast<long>(value.size());
         j += step) {
      const std::size_t i = static_cast<std::size_t>(j);
      if (!std::isfinite(value[i])) continue;
      if (value[i] < half) {
        const double t = (value[inside] - half) / (value[inside] - value[i]);
        return distance_m[inside] + t * (distance_m[i] - distance_m[inside]);
      }
      inside = i;
    }
    return distance_m[inside];
  };
  return std::abs(crossing(+1) - crossing(-1));
}

}  // namespace avatar
