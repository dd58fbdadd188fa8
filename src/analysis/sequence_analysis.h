// A sequence of load stations analysed pair by pair (station k-1 to k), with cumulative
// rotations from the first station, written as the output folder of `avatar analyze`:
//   bands.csv                  one row per pair: band planes (strain, rotation), thickness,
//                              dilatancy and friction angles, Mohr-Coulomb and Roscoe predictions
//   band_inclination.png       their evolution over the sequence
//   peak.csv                   the Mohr-Coulomb and Roscoe inclinations at the peak angles
//   pair_<k-1>_<k>/grains.csv  per grain: displacement, rotation, strain, outlier flags, distance
//                              from the band;  grains.vtk the same as VTK point data
//   pair_<k-1>_<k>/profile.csv strain and rotation against distance from the band
//   pair_<k-1>_<k>/stress.csv  stress and fabric of the specimen, the band volume and the rest
//   pair_<k-1>_<k>/rose.csv    equal-area rose diagrams of contact normals and forces
//   pair_<k-1>_<k>/*.png       strain and rotation maps on the band-aligned slice, profiles,
//                              force roses inside and outside the band, the fabric hemisphere
// Every file is written whole (temporary file + rename).
#pragma once

#include "avatar/dem/analysis/station_pair_analysis.h"

#include <functional>
#include <string>
#include <vector>

namespace avatar {

struct SequenceOptions {
  AnalysisOptions analysis;
  std::vector<double> labels;  ///< per station (e.g. axial strain); empty: station index
  std::string labelName = "station";
  bool figures = true;
  std::function<void(const std::string&)> progress;  ///< one line per finished pair
};

struct PairSummary {
  std::size_t from = 0, to = 0;
  double labelFrom = 0, labelTo = 0;
  std::size_t grains = 0;
  BandPlane bandFromStrain, bandFromRotation;
  double thickness_m = 0, grainDiameter_m = 0;
  double bandDilatancy_deg = 0, roscoe_deg = 0, mohrCoulomb_deg = 0, bandFriction_deg = 0;
  bool hasContacts = false;
};

/// The band inclination predicted at the peak: Mohr-Coulomb from the largest mobilised friction
/// angle in the band over the sequence, Roscoe from the largest dilatancy angle (thesis 4.5).
struct PeakPrediction {
  double frictionMax_deg = 0, dilatancyMax_deg = 0;
  double mohrCoulomb_deg = 0, roscoe_deg = 0;
  double lastInclination_deg = 0;  ///< the strain band of the last pair with one
};
PeakPrediction peakPrediction(const std::vector<PairSummary>& pairs);

/// Analyses stations[k-1] -> stations[k] for every k and writes `outputDir` (created).
std::vector<PairSummary> analyzeSequence(const std::vector<Station>& stations,
                                         const SequenceOptions& options,
                                         const std::string& outputDir);

}  // namespace avatar
