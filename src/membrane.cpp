#include "avatar/dem/membrane.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

Membrane::Membrane(const MembraneOptions& o) : options_(o) {
  if (!(o.radius_m > 0) || !(o.sphereRadius_m > 0) || !(o.top_m > o.bottom_m))
    throw std::invalid_argument(
        "membrane: radius and sphere radius must be positive and top above bottom (m)");
  perRing_ =
      std::max(6, static_cast<int>(std::lround(2 * kPi * o.radius_m / (2 * o.sphereRadius_m))));
  const double spacing = 2 * kPi * o.radius_m / perRing_;
  rings_ = std::max(
      2,
      static_cast<int>(std::lround((o.top_m - o.bottom_m) / (0.5 * std::sqrt(3.0) * spacing))) + 1);
  const double dz = (o.top_m - o.bottom_m) / (rings_ - 1);
  for (int r = 0; r < rings_; ++r)
    for (int k = 0; k < perRing_; ++k) {
      const double angle = 2 * kPi * (k + 0.5 * (r % 2)) / perRing_;
      reference_.push_back(o.axisPoint_m +
                           Eigen::Vector3d(o.radius_m * std::cos(angle),
                                           o.radius_m * std::sin(angle),
                                           o.bottom_m + r * dz - o.axisPoint_m.z()));
    }
  auto at = [&](int r, int k) {
    return static_cast<std::size_t>(r) * perRing_ +
           static_cast<std::size_t>((k + perRing_) % perRing_);
  };
  auto bond = [&](std::size_t i, std::size_t j) {
    bonds_.push_back({i, j, reference_[j] - reference_[i]});
  };
  for (int r = 0; r < rings_; ++r)
    for (int k = 0; k < perRing_; ++k) {
      bond(at(r, k), at(r, k + 1));
      if (r + 1 == rings_) continue;
      // Ring r + 1 is shifted by half a sphere forwards when r is even, backwards when odd.
      const int lower = r % 2 == 0 ? k - 1 : k, upper = r % 2 == 0 ? k : k + 1;
      bond(at(r, k), at(r + 1, lower));
      bond(at(r, k), at(r + 1, upper));
      triangles_.push_back({at(r, k), at(r, k + 1), at(r + 1, upper)});
      triangles_.push_back({at(r, k), at(r + 1, upper), at(r + 1, lower)});
    }
}

std::size_t Membrane::body(int ring, int k) const {
  return first_ + static_cast<std::size_t>(ring) * perRing_ + static_cast<std::size_t>(k);
}

std::vector<Body> Membrane::makeBodies(const AvatarPtr& sphere, std::size_t firstBody) {
  first_ = firstBody;
  std::vector<Body> bodies;
  const double d = sphere->equivalentDiameter_vox() * sphere->voxelSize_m();
  if (std::abs(d - 2 * options_.sphereRadius_m) > 0.05 * d)
    throw std::invalid_argument(
        "membrane: the sphere avatar's diameter does not match the sphere radius");
  for (std::size_t i = 0; i < reference_.size(); ++i) {
    Body b =
        makeBody(sphere, reference_[i], Eigen::Quaterniond::Identity(), options_.density_kg_m3);
    b.group = 1;
    const int ring = static_cast<int>(i / perRing_);
    b.fixed = ring == 0 || ring == rings_ - 1;
    bodies.push_back(b);
  }
  return bodies;
}

void Membrane::addForces(const std::vector<Body>& bodies, double pressure_Pa,
                         std::vector<Eigen::Vector3d>& force) const {
  auto x = [&](std::size_t i) -> const Eigen::Vector3d& { return bodies[first_ + i].position_m; };
  for (const Bond& b : bonds_) {
    const Eigen::Vector3d d = x(b.j) - x(b.i);
    const double length = d.norm();
    if (!(length > 0)) continue;
    const Eigen::Vector3d u = d / length;
    const Eigen::Vector3d slip = d - b.reference_m;
    const Eigen::Vector3d f = options_.bondNormal_N_m * (length - b.reference_m.norm()) * u +
                              options_.bondShear_N_m * (slip - slip.dot(u) * u);
    force[first_ + b.i] += f;
    force[first_ + b.j] -= f;
  }
  if (pressure_Pa == 0.0) return;
  for (const auto& t : triangles_) {
    const Eigen::Vector3d a = x(t[0]), b = x(t[1]), c = x(t[2]);
    Eigen::Vector3d areaVector = 0.5 * (b - a).cross(c - a);  // |.| = area
    // Inwards: against the radial direction of the triangle's centroid.
    Eigen::Vector3d radial = (a + b + c) / 3.0 - options_.axisPoint_m;
    radial.z() = 0.0;
    if (areaVector.dot(radial) > 0) areaVector = -areaVector;
    const Eigen::Vector3d share = pressure_Pa * areaVector / 3.0;
    for (std::size_t v : t) force[first_ + v] += share;
  }
}

double Membrane::enclosedVolume_m3(const std::vector<Body>& bodies) const {
  // Divergence theorem over the closed centre surface: lateral triangles plus fans closing the
  // end rows, V = (1/3) sum (c - o) . n A with o on the axis; then the offset to the inner
  // surface, V_inner = V - d A_lateral + pi d^2 H (exact for a cylinder).
  auto x = [&](std::size_t i) -> const Eigen::Vector3d& { return bodies[first_ + i].position_m; };
  Eigen::Vector3d o = options_.axisPoint_m;
  o.z() = 0.5 * (options_.bottom_m + options_.top_m);
  double volume = 0.0, lateral = 0.0;
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 const Eigen::Vector3d& outward) {
    Eigen::Vector3d n = 0.5 * (b - a).cross(c - a);
    if (n.dot(outward) < 0) n = -n;
    volume += ((a + b + c) / 3.0 - o).dot(n) / 3.0;
    return n.norm();
  };
  for (const auto& t : triangles_) {
    Eigen::Vector3d radial = (x(t[0]) + x(t[1]) + x(t[2])) / 3.0 - options_.axisPoint_m;
    radial.z() = 0.0;
    lateral += add(x(t[0]), x(t[1]), x(t[2]), radial);
  }
  double height = 0.0;
  for (int ring : {0, rings_ - 1}) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < perRing_; ++k) centre += x(static_cast<std::size_t>(ring) * perRing_ + k);
    centre /= perRing_;
    height += ring == 0 ? -centre.z() : centre.z();
    const Eigen::Vector3d outward(0, 0, ring == 0 ? -1.0 : 1.0);
    for (int k = 0; k < perRing_; ++k)
      add(centre, x(static_cast<std::size_t>(ring) * perRing_ + k),
          x(static_cast<std::size_t>(ring) * perRing_ + (k + 1) % perRing_), outward);
  }
  const double d = innerDepth_m();
  return volume - d * lateral + kPi * d * d * height;
}

double Membrane::innerDepth_m() const {
  const double r = options_.sphereRadius_m, a = 0.5 * options_.nestingGrainDiameter_m;
  if (!(a > 0.0)) return r;
  // A grain of radius a resting on three touching spheres (centres an equilateral triangle of
  // side 2r, circumradius 2r / sqrt 3) has its centre sqrt((r + a)^2 - 4r^2/3) inside their
  // plane; a grain too small to rest there falls through, and the depth is capped at r's tip.
  const double h2 = (r + a) * (r + a) - 4.0 * r * r / 3.0;
  return h2 > a * a ? std::min(std::sqrt(h2) - a, r) : r;
}

double Membrane::ringRadius_m(const std::vector<Body>& bodies, int ring) const {
  double sum = 0.0;
  for (int k = 0; k < perRing_; ++k) {
    Eigen::Vector3d d = bodies[body(ring, k)].position_m - options_.axisPoint_m;
    d.z() = 0.0;
    sum += d.norm();
  }
  return sum / perRing_;
}

std::vector<Eigen::Vector2d> Membrane::radiusProfile_m(const std::vector<Body>& bodies) const {
  std::vector<Eigen::Vector2d> profile;
  for (int ring = 0; ring < rings_; ++ring) {
    double z = 0.0;
    for (int k = 0; k < perRing_; ++k) z += bodies[body(ring, k)].position_m.z() / perRing_;
    profile.emplace_back(z, ringRadius_m(bodies, ring) - innerDepth_m());
  }
  return profile;
}

}  // namespace avatar
