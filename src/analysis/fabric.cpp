#include "avatar/dem/analysis/fabric.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

EqualAreaHemisphere::EqualAreaHemisphere(int bins) : bins_(bins) {
  if (bins < 1) throw std::invalid_argument("an equal-area hemisphere needs at least one bin");
  // Cap: one region of area 2 pi / bins, i.e. z in [1 - 1/bins, 1].
  collars_.push_back({1.0, 1.0 - 1.0 / bins, 1, 0});
  if (bins == 1) {
    collars_[0].zBottom = 0.0;
    return;
  }
  const double capAngle = std::acos(1.0 - 1.0 / bins);
  const double idealSide = std::sqrt(2 * kPi / bins);  // angular side of a square region
  const int collars =
      std::max(1, static_cast<int>(std::lround((0.5 * kPi - capAngle) / idealSide)));
  const double step = (0.5 * kPi - capAngle) / collars;
  int assigned = 1;
  double carry = 0.0;
  for (int c = 0; c < collars; ++c) {
    // Ideal count from the equal-angle collar's area, rounded with the rounding error carried on,
    // then the collar's lower edge moved so its area is exactly count * 2 pi / bins.
    const double top = capAngle + c * step, bottom = capAngle + (c + 1) * step;
    const double ideal = (std::cos(top) - std::cos(bottom)) * bins + carry;
    int count =
        c + 1 == collars ? bins - assigned : std::max(1, static_cast<int>(std::lround(ideal)));
    count = std::min(count, bins - assigned - (collars - c - 1));
    carry = ideal - count;
    const double zTop = collars_.back().zBottom;
    const double zBottom =
        c + 1 == collars ? 0.0 : 1.0 - static_cast<double>(assigned + count) / bins;
    collars_.push_back({zTop, zBottom, count, assigned});
    assigned += count;
  }
}

double EqualAreaHemisphere::binArea_sr() const { return 2 * kPi / bins_; }

int EqualAreaHemisphere::binOf(const Eigen::Vector3d& d) const {
  Eigen::Vector3d n = d.normalized();
  if (n.z() < 0) n = -n;
  // The collar from z: every region has the same area, so the count of regions above z is
  // (1 - z) * bins; the collar is the one whose range holds z.
  for (const Collar& c : collars_) {
    if (n.z() < c.zBottom && &c != &collars_.back()) continue;
    double azimuth = std::atan2(n.y(), n.x());
    if (azimuth < 0) azimuth += 2 * kPi;
    const int sector = std::min(c.sectors - 1, static_cast<int>(azimuth / (2 * kPi) * c.sectors));
    return c.firstBin + sector;
  }
  return bins_ - 1;
}

Eigen::Vector3d EqualAreaHemisphere::centre(int bin) const {
  for (const Collar& c : collars_) {
    if (bin >= c.firstBin + c.sectors) continue;
    const double z = c.sectors == 1 && c.firstBin == 0 ? 1.0 : 0.5 * (c.zTop + c.zBottom);
    const double azimuth = (bin - c.firstBin + 0.5) * 2 * kPi / c.sectors;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * std::cos(azimuth), r * std::sin(azimuth), z};
  }
  throw std::out_of_range("bin index outside the hemisphere partition");
}

RoseDiagram roseDiagram(const EqualAreaHemisphere& bins,
                        const std::vector<StationContact>& contacts, double volume_m3,
                        const std::function<bool(const StationContact&)>& select) {
  if (!(volume_m3 > 0.0)) throw std::invalid_argument("rose diagram: the volume must be positive");
  RoseDiagram r;
  r.contacts.assign(bins.bins(), 0.0);
  r.force_N.assign(bins.bins(), 0.0);
  r.volume_m3 = volume_m3;
  for (const StationContact& c : contacts) {
    if (select && !select(c)) continue;
    r.contacts[bins.binOf(c.normal)] += 1.0;
    const double f = c.force_N.norm();
    if (f > 0) r.force_N[bins.binOf(c.force_N)] += f;
    ++r.total;
  }
  return r;
}

Eigen::Matrix3d fabricTensor(const std::vector<StationContact>& contacts,
                             const std::function<bool(const StationContact&)>& select) {
  Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (const StationContact& c : contacts)
    if (!select || select(c)) {
      const Eigen::Vector3d u = c.normal.normalized();
      f += u * u.transpose();
      ++n;
    }
  return n ? Eigen::Matrix3d(f / static_cast<double>(n)) : f;
}

double fabricAnisotropy(const Eigen::Matrix3d& fabric) {
  const Eigen::Matrix3d a = 7.5 * (fabric - fabric.trace() / 3.0 * Eigen::Matrix3d::Identity());
  return std::sqrt(1.5 * (a.array() * a.array()).sum());
}

std::vector<double> planarRose(const std::vector<Eigen::Vector3d>& d,
                               const std::vector<double>& weight, const Eigen::Vector3d& e1,
                               const Eigen::Vector3d& e2, int sectors) {
  std::vector<double> rose(sectors, 0.0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double x = d[i].dot(e1), y = d[i].dot(e2);
    if (x == 0 && y == 0) continue;
    for (double angle : {std::atan2(y, x), std::atan2(-y, -x)}) {
      if (angle < 0) angle += 2 * kPi;
      rose[std::min(sectors - 1, static_cast<int>(angle / (2 * kPi) * sectors))] += 0.5 * weight[i];
    }
  }
  return rose;
}

}  // namespace avatar
