// Fabric: the hemisphere bins have equal areas (checked by counting a Fibonacci lattice of
// directions, independent of the construction), rose counts add up to the contacts, and the
// fabric tensor and anisotropy take their closed-form values.
#include "avatar/dem/analysis/fabric.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avatar;

namespace {

// Quasi-uniform directions on the sphere (golden-angle spiral): equal area per point.
std::vector<Eigen::Vector3d> fibonacciSphere(int n) {
  std::vector<Eigen::Vector3d> d(n);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1 - z * z);
    d[i] = {r * std::cos(golden * i), r * std::sin(golden * i), z};
  }
  return d;
}

}  // namespace

TEST_CASE("equal-area hemisphere bins: areas equal within 1 %, every direction binned",
          "[analysis]") {
  for (int bins : {1, 7, 50, 200, 600}) {
    const EqualAreaHemisphere h(bins);
    CHECK(h.binArea_sr() == Approx(2 * M_PI / bins));
    std::vector<double> count(bins, 0.0);
    const std::vector<Eigen::Vector3d> d = fibonacciSphere(4000000);
    for (const Eigen::Vector3d& v : d) count[h.binOf(v)] += 1.0;
    const double expected = static_cast<double>(d.size()) / bins;
    double worst = 0.0;
    for (double c : count) worst = std::max(worst, std::abs(c / expected - 1));
    INFO(bins << " bins, " << h.collars().size() << " collars, worst area error " << worst);
    CHECK(worst < 0.01);
    // Each bin's centre lies in its own bin.
    for (int b = 0; b < bins; ++b) CHECK(h.binOf(h.centre(b)) == b);
  }
}

TEST_CASE("rose diagram counts sum to the contacts, per unit volume", "[analysis]") {
  std::vector<StationContact> c;
  const std::vector<Eigen::Vector3d> d = fibonacciSphere(999);
  for (std::size_t i = 0; i < d.size(); ++i)
    c.push_back({0, static_cast<int64_t>(i % 5) - 1, {0, 0, 0}, d[i], 2.0 * d[i], {0, 0, 0}});
  const EqualAreaHemisphere h(100);
  const RoseDiagram all = roseDiagram(h, c, 2e-9);
  double sum = 0.0, force = 0.0;
  for (int b = 0; b < h.bins(); ++b) {
    sum += all.contacts[b];
    force += all.force_N[b];
  }
  CHECK(all.total == c.size());
  CHECK(sum == Approx(999.0));
  CHECK(force == Approx(2.0 * 999));
  CHECK(all.contactsPerVolume(0) == Approx(all.contacts[0] / 2e-9));
  const RoseDiagram walls =
      roseDiagram(h, c, 2e-9, [](const StationContact& k) { return k.b < 0; });
  CHECK(walls.total == 200);  // b = -1 for one contact in five
}

TEST_CASE("fabric tensor and anisotropy in closed form", "[analysis]") {
  std::vector<StationContact> aligned(10);
  for (auto& k : aligned) k.normal = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d fz = fabricTensor(aligned);
  CHECK((fz - Eigen::Vector3d(0, 0, 1).asDiagonal().toDenseMatrix()).norm() < 1e-15);
  // a' = 15/2 diag(-1/3, -1/3, 2/3): sqrt(3/2 (6.25 + 6.25 + 25)) = 7.5.
  CHECK(fabricAnisotropy(fz) == Approx(7.5));
  // A density E(n) = (1 + a'_ij n_i n_j) / 4 pi with a' = diag(-0.2, -0.2, 0.4): weight a uniform
  // lattice of directions by it and recover a' (quadrature error only).
  std::vector<StationContact> weighted;
  const Eigen::Matrix3d a = Eigen::Vector3d(-0.2, -0.2, 0.4).asDiagonal();
  const std::vector<Eigen::Vector3d> d = fibonacciSphere(200000);
  Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (const Eigen::Vector3d& n : d) {
    const double w = 1 + n.dot(a * n);
    f += w * n * n.transpose();
    total += w;
  }
  f /= total;
  const Eigen::Matrix3d recovered = 7.5 * (f - Eigen::Matrix3d::Identity() / 3);
  CHECK((recovered - a).norm() < 1e-4);
  CHECK(fabricAnisotropy(f) == Approx(std::sqrt(1.5 * 0.24)).epsilon(1e-4));
  std::vector<StationContact> iso;
  for (const Eigen::Vector3d& n : d) iso.push_back({0, 1, {0, 0, 0}, n, {0, 0, 0}, {0, 0, 0}});
  CHECK(fabricAnisotropy(fabricTensor(iso)) < 1e-4);
}
