// One station pair analysed as in the thesis's chapter 4: per-grain increments (rotation, local
// strain), the shear band from strain and from rotation outliers, profiles across the band and
// its thickness, and, where the later station has contacts, the average stress and fabric of
// the specimen, of the band volume and of the rest, with the Mohr-Coulomb and Roscoe
// predictions of the band's inclination.
#pragma once

#include "avatar/dem/analysis/contact_stress.h"
#include "avatar/dem/analysis/fabric.h"
#include "avatar/dem/analysis/grain_increments.h"
#include "avatar/dem/analysis/shear_band.h"

#include <optional>

namespace avatar {

struct AnalysisOptions {
  Eigen::Vector3d loadingAxis = Eigen::Vector3d::UnitZ();
  double outlierSigmas = 2.0;     ///< band grains: above mean + this many standard deviations
  double grainDiameter_m = 0.0;   ///< D50; 0: the median Delaunay edge of the first station
  double bandThickness_D50 = 10;  ///< the band volume for stress and fabric (the thesis's 10 D50)
  double volume_m3 = 0.0;         ///< specimen volume for the stress; 0: the centroids' hull
  int roseBins = 200;             ///< equal-area bins on the hemisphere
  /// A band given by the user (point and normal; `found` = true) for the profiles, the band
  /// volume and the inside/outside stress and fabric; unset: the band from strain outliers.
  std::optional<BandPlane> givenBand;
};

struct RegionStress {
  double volume_m3 = 0.0;
  std::size_t contacts = 0;
  Eigen::Matrix3d stress_Pa = Eigen::Matrix3d::Zero();
  PrincipalStress principal;
  Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
  double anisotropy = 0.0;
  RoseDiagram rose;
};

struct PairAnalysis {
  Increments increments;
  double grainDiameter_m = 0.0;
  BandPlane bandFromStrain, bandFromRotation;
  BandPlane referenceBand;  ///< the given band, or bandFromStrain: what the rest refers to
  std::vector<bool> strainOutlier, rotationOutlier;  ///< per grain of `increments`
  BandProfile profile;                               ///< across referenceBand, bins of D50 / 2
  double bandThickness_m = 0.0;                      ///< width at half height of the strain profile
  std::vector<double> distanceFromBand_m;            ///< per grain, signed, from referenceBand
  Eigen::Matrix3d bandStrain = Eigen::Matrix3d::Zero();  ///< best fit over the band volume's grains
  double bandDilatancy_deg = 0.0;
  double roscoe_deg = 0.0, mohrCoulomb_deg = 0.0;  ///< predicted inclinations (contacts needed)
  bool hasContacts = false;
  RegionStress specimen, band, outside;
};

PairAnalysis analyzeStationPair(const Station& from, const Station& to, const AnalysisOptions& o);

/// Sum of the tetrahedra's volumes (m^3), optionally only those whose centroid `select` accepts.
double tetrahedraVolume_m3(const std::vector<GrainIncrement>& grains,
                           const std::vector<std::array<int, 4>>& tetrahedra,
                           const std::function<bool(const Eigen::Vector3d&)>& select = {});

}  // namespace avatar
