#include "avatar/dem/analysis/station_pair_analysis.h"

#include "avatar/dem/analysis/best_fit_strain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
namespace {

double medianNeighbourDistance_m(const Increments& inc) {
  std::vector<double> edges;
  for (const auto& t : inc.tetrahedra)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        edges.push_back((inc.grains[t[i]].position_m - inc.grains[t[j]].position_m).norm());
  if (edges.empty()) return 0.0;
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  return edges[edges.size() / 2];
}

RegionStress regionStress(const std::vector<StationContact>& contacts, double volume_m3,
                          const std::function<bool(const StationContact&)>& select,
                          const EqualAreaHemisphere& bins, const Eigen::Vector3d& axis) {
  RegionStress r;
  r.volume_m3 = volume_m3;
  if (!(volume_m3 > 0)) return r;
  r.stress_Pa = christoffersenStress_Pa(contacts, volume_m3, select);
  r.principal = principalStress(r.stress_Pa, axis);
  // Fabric and roses describe grain-grain contacts; walls carry stress but are not fabric.
  auto grainGrain = [&](const StationContact& c) { return c.b >= 0 && (!select || select(c)); };
  r.fabric = fabricTensor(contacts, grainGrain);
  r.anisotropy = fabricAnisotropy(r.fabric);
  r.rose = roseDiagram(bins, contacts, volume_m3, grainGrain);
  r.contacts = r.rose.total;
  return r;
}

}  // namespace

double tetrahedraVolume_m3(const std::vector<GrainIncrement>& grains,
                           const std::vector<std::array<int, 4>>& tetrahedra,
                           const std::function<bool(const Eigen::Vector3d&)>& select) {
  double v = 0.0;
  for (const auto& t : tetrahedra) {
    const Eigen::Vector3d& a = grains[t[0]].position_m;
    const Eigen::Vector3d b = grains[t[1]].position_m - a, c = grains[t[2]].position_m - a,
                          d = grains[t[3]].position_m - a;
    if (select && !select(a + 0.25 * (b + c + d))) continue;
    v += std::abs(b.dot(c.cross(d))) / 6.0;
  }
  return v;
}

PairAnalysis analyzeStationPair(const Station& from, const Station& to, const AnalysisOptions& o) {
  PairAnalysis r;
  r.increments = grainIncrements(from, to);
  const std::vector<GrainIncrement>& g = r.increments.grains;
  if (g.size() < 5)
    throw std::invalid_argument("analysis: fewer than 5 grains are present in both stations");
  r.grainDiameter_m =
      o.grainDiameter_m > 0 ? o.grainDiameter_m : medianNeighbourDistance_m(r.increments);

  std::vector<Eigen::Vector3d> x(g.size());
  std::vector<double> strain(g.size()), rotation(g.size());
  std::vector<bool> interior(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    x[i] = g[i].position_m;
    strain[i] = g[i].deviatoricStrain;
    rotation[i] = g[i].rotationAngle_rad;
    // Hull grains have one-sided neighbourhoods (and touch the boundaries): kept out of the
    // band statistics, as their strain is an artefact of the triangulation's edge.
    interior[i] = !g[i].onHull;
  }
  std::vector<bool> strainUsable = interior;
  for (std::size_t i = 0; i < g.size(); ++i) strainUsable[i] = interior[i] && g[i].strainValid;
  r.strainOutlier = flagOutliers(strain, strainUsable, o.outlierSigmas);
  r.rotationOutlier = flagOutliers(rotation, interior, o.outlierSigmas);
  r.bandFromStrain = fitBandPlane(x, r.strainOutlier, o.loadingAxis);
  r.bandFromRotation = fitBandPlane(x, r.rotationOutlier, o.loadingAxis);

  r.referenceBand = o.givenBand ? *o.givenBand : r.bandFromStrain;
  if (o.givenBand) {
    r.referenceBand.normal.normalize();
    bandAngles(r.referenceBand.normal, o.loadingAxis, r.referenceBand.inclination_deg,
               r.referenceBand.orientation_deg);
  }
  const BandPlane& band = r.referenceBand;
  r.distanceFromBand_m.assign(g.size(), std::numeric_limits<double>::quiet_NaN());
  if (band.found) {
    for (std::size_t i = 0; i < g.size(); ++i)
      r.distanceFromBand_m[i] = band.normal.dot(x[i] - band.point_m);
    r.profile = bandProfile(g, band, 0.5 * r.grainDiameter_m);
    r.bandThickness_m = profileWidth_m(r.profile.distance_m, r.profile.meanStrain);
  }

  const double halfBand = 0.5 * o.bandThickness_D50 * r.grainDiameter_m;
  auto inBand = [&](const Eigen::Vector3d& p) {
    return band.found && std::abs(band.normal.dot(p - band.point_m)) <= halfBand;
  };
  if (band.found) {
    std::vector<int> members;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (inBand(x[i])) members.push_back(static_cast<int>(i));
    std::vector<Eigen::Vector3d> u(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) u[i] = g[i].displacement_m;
    const BestFitStrain fit = bestFitStrain(x, u, members);
    if (fit.valid) {
      r.bandStrain = fit.strain;
      r.bandDilatancy_deg = dilatancyAngle_deg(fit.strain);
      r.roscoe_deg = roscoeInclination_deg(r.bandDilatancy_deg);
    }
  }

  r.hasContacts = !to.contacts.empty();
  if (r.hasContacts) {
    const EqualAreaHemisphere bins(o.roseBins);
    const double hull = tetrahedraVolume_m3(g, r.increments.tetrahedra);
    const double total = o.volume_m3 > 0 ? o.volume_m3 : hull;
    r.specimen = regionStress(to.contacts, total, {}, bins, o.loadingAxis);
    if (band.found) {
      // The band's share of the specimen volume, from the Delaunay cells whose centroid is in it.
      const double bandShare = tetrahedraVolume_m3(g, r.increments.tetrahedra, inBand) / hull;
      auto inside = [&](const StationContact& c) { return inBand(c.point_m); };
      auto outside = [&](const StationContact& c) { return !inBand(c.point_m); };
      r.band = regionStress(to.contacts, bandShare * total, inside, bins, o.loadingAxis);
      r.outside = regionStress(to.contacts, (1 - bandShare) * total, outside, bins, o.loadingAxis);
      r.mohrCoulomb_deg = mohrCoulombInclination_deg(r.band.principal.mobilisedFriction_deg);
    }
  }
  return r;
}

}  // namespace avatar
