#include "avatar/dem/body.h"

#include <stdexcept>

namespace avatar {

Eigen::Quaterniond randomOrientation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

Body makeBody(AvatarPtr avatar, const Eigen::Vector3d& position_m,
              const Eigen::Quaterniond& orientation, double density_kg_m3) {
  if (!avatar) throw std::invalid_argument("makeBody: no avatar");
  Body b;
  const double rho = density_kg_m3 > 0.0 ? density_kg_m3 : avatar->material().density_kg_m3;
  b.mass_kg = avatar->mass_kg(rho);
  b.inertia_kgm2 = avatar->principalInertia_kgm2(rho);
  b.avatar = std::move(avatar);
  b.position_m = position_m;
  b.orientation = orientation.normalized();
  return b;
}

}  // namespace avatar
