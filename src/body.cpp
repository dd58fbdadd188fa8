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

std::vector<Eigen::Quaterniond> grainOrientations(const std::vector<Body>& bodies) {
  std::vector<Eigen::Quaterniond> q;
  for (const Body& b : bodies)
    if (b.group == 0) q.push_back(b.orientation);
  return q;
}

std::vector<double> grainRotationAngles_rad(const std::vector<Eigen::Quaterniond>& start,
                                            const std::vector<Body>& bodies) {
  const std::vector<Eigen::Quaterniond> now = grainOrientations(bodies);
  if (now.size() != start.size())
    throw std::invalid_argument("grain rotations: the bodies are not the grains of the start");
  std::vector<double> angle(now.size());
  for (std::size_t g = 0; g < now.size(); ++g) angle[g] = now[g].angularDistance(start[g]);
  return angle;
}

}  // namespace avatar
