#include "avatar/dem/analysis/grain_increments.h"

#include "avatar/dem/analysis/best_fit_strain.h"
#include "avatar/dem/analysis/delaunay/delaunay_neighbours.h"

#include <tbb/parallel_for.h>

namespace avatar {

Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1) {
  const Eigen::AngleAxisd aa((q1 * q0.conjugate()).normalized());
  return aa.angle() * aa.axis();
}

std::vector<GrainIncrement> grainRotations(const Station& from, const Station& to) {
  // Both stations are sorted by id: one merge pass matches them.
  std::vector<GrainIncrement> out;
  std::size_t j = 0;
  for (const GrainPose& g : from.grains) {
    while (j < to.grains.size() && to.grains[j].id < g.id) ++j;
    if (j == to.grains.size()) break;
    if (to.grains[j].id != g.id) continue;
    GrainIncrement inc;
    inc.id = g.id;
    inc.position_m = g.centroid_m;
    inc.displacement_m = to.grains[j].centroid_m - g.centroid_m;
    inc.rotation_rad = rotationVector(g.orientation, to.grains[j].orientation);
    inc.rotationAngle_rad = inc.rotation_rad.norm();
    out.push_back(inc);
  }
  return out;
}

Increments grainIncrements(const Station& from, const Station& to) {
  Increments out;
  out.grains = grainRotations(from, to);
  std::vector<Eigen::Vector3d> x(out.grains.size()), u(out.grains.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = out.grains[i].position_m;
    u[i] = out.grains[i].displacement_m;
  }
  const DelaunayNeighbourhoods d = delaunayNeighbourhoods(x);
  out.tetrahedra = d.tetrahedra;
  // Each grain's fit reads shared inputs and writes only its own entry: thread-count independent.
  tbb::parallel_for(std::size_t(0), x.size(), [&](std::size_t i) {
    std::vector<int> set = d.neighbours[i];
    set.push_back(static_cast<int>(i));
    const BestFitStrain fit = bestFitStrain(x, u, set);
    GrainIncrement& g = out.grains[i];
    g.onHull = d.onHull[i];
    g.strainValid = fit.valid && !d.neighbours[i].empty();
    g.strain = fit.strain;
    g.deviatoricStrain = g.strainValid ? deviatoricStrainInvariant(fit.strain)
                                       : std::numeric_limits<double>::quiet_NaN();
  });
  return out;
}

}  // namespace avatar
