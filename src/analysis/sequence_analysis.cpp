#include "avatar/dem/analysis/sequence_analysis.h"

#include "avatar/dem/analysis/analysis_figures.h"
#include "avatar/dem/analysis/analysis_tables.h"
#include "avatar/dem/plot/charts.h"
#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace avatar {
namespace {

std::string pairFolder(std::size_t from, std::size_t to) {
  std::ostringstream s;
  s << "pair_" << std::setw(3) << std::setfill('0') << from << '_' << std::setw(3) << to;
  return s.str();
}

void writeBandTable(const std::string& path, const std::vector<PairSummary>& pairs,
                    const std::string& labelName) {
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "from,to," << labelName << "_from," << labelName
        << "_to,grains,theta_strain_deg,phi_strain_deg,band_grains_strain,theta_rotation_deg,"
           "phi_rotation_deg,band_grains_rotation,thickness_m,thickness_d50,d50_m,"
           "band_dilatancy_deg,roscoe_deg,band_friction_deg,mohr_coulomb_deg\n";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const PairSummary& p : pairs) {
      const BandPlane &s = p.bandFromStrain, &r = p.bandFromRotation;
      out << p.from << ',' << p.to << ',' << p.labelFrom << ',' << p.labelTo << ',' << p.grains
          << ',' << (s.found ? s.inclination_deg : nan) << ','
          << (s.found ? s.orientation_deg : nan) << ',' << s.grains << ','
          << (r.found ? r.inclination_deg : nan) << ',' << (r.found ? r.orientation_deg : nan)
          << ',' << r.grains << ',' << p.thickness_m << ',' << p.thickness_m / p.grainDiameter_m
          << ',' << p.grainDiameter_m << ',' << p.bandDilatancy_deg << ',' << p.roscoe_deg << ','
          << (p.hasContacts ? p.bandFriction_deg : nan) << ','
          << (p.hasContacts ? p.mohrCoulomb_deg : nan) << '\n';
    }
  });
}

}  // namespace

PeakPrediction peakPrediction(const std::vector<PairSummary>& pairs) {
  PeakPrediction p;
  for (const PairSummary& s : pairs) {
    if (!s.bandFromStrain.found) continue;
    if (s.hasContacts) p.frictionMax_deg = std::max(p.frictionMax_deg, s.bandFriction_deg);
    p.dilatancyMax_deg = std::max(p.dilatancyMax_deg, s.bandDilatancy_deg);
    p.lastInclination_deg = s.bandFromStrain.inclination_deg;
  }
  p.mohrCoulomb_deg = mohrCoulombInclination_deg(p.frictionMax_deg);
  p.roscoe_deg = roscoeInclination_deg(p.dilatancyMax_deg);
  return p;
}

std::vector<PairSummary> analyzeSequence(const std::vector<Station>& stations,
                                         const SequenceOptions& o, const std::string& outputDir) {
  if (stations.size() < 2) throw std::invalid_argument("analysis needs at least two stations");
  if (!o.labels.empty() && o.labels.size() != stations.size())
    throw std::invalid_argument("analysis: " + std::to_string(o.labels.size()) +
                                " labels given for " + std::to_string(stations.size()) +
                                " stations (give one per station)");
  std::filesystem::create_directories(outputDir);
  const EqualAreaHemisphere bins(o.analysis.roseBins);
  std::vector<PairSummary> summaries;
  for (std::size_t k = 1; k < stations.size(); ++k) {
    const PairAnalysis a = analyzeStationPair(stations[k - 1], stations[k], o.analysis);
    // Cumulative rotations from the first station, matched to this pair's grains by id.
    std::unordered_map<int64_t, double> total;
    for (const GrainIncrement& g : grainRotations(stations[0], stations[k]))
      total[g.id] = g.rotationAngle_rad;
    std::vector<double> cumulative;
    for (const GrainIncrement& g : a.increments.grains) {
      const auto it = total.find(g.id);
      cumulative.push_back(it == total.end() ? std::numeric_limits<double>::quiet_NaN()
                                             : it->second);
    }
    const std::string dir = outputDir + "/" + pairFolder(k - 1, k);
    std::filesystem::create_directories(dir);
    writeGrainTable(dir + "/grains.csv", a, cumulative);
    writeGrainVtk(dir + "/grains.vtk", a, cumulative);
    writeProfileTable(dir + "/profile.csv", a);
    if (a.hasContacts) {
      writeStressTable(dir + "/stress.csv", a);
      writeRoseTable(dir + "/rose.csv", a, bins);
    }
    PairSummary s;
    s.from = k - 1;
    s.to = k;
    s.labelFrom = o.labels.empty() ? static_cast<double>(k - 1) : o.labels[k - 1];
    s.labelTo = o.labels.empty() ? static_cast<double>(k) : o.labels[k];
    s.grains = a.increments.grains.size();
    s.bandFromStrain = a.bandFromStrain;
    s.bandFromRotation = a.bandFromRotation;
    s.thickness_m = a.bandThickness_m;
    s.grainDiameter_m = a.grainDiameter_m;
    s.bandDilatancy_deg = a.bandDilatancy_deg;
    s.roscoe_deg = a.roscoe_deg;
    s.mohrCoulomb_deg = a.mohrCoulomb_deg;
    s.bandFriction_deg = a.band.principal.mobilisedFriction_deg;
    s.hasContacts = a.hasContacts;
    if (o.figures)
      writePairFigures(dir, a, o.analysis, bins,
                       o.labelName + " " + plot::formatValue(s.labelFrom) + " to " +
                           plot::formatValue(s.labelTo));
    summaries.push_back(s);
    if (o.progress)
      o.progress(pairFolder(k - 1, k) + ": " + std::to_string(s.grains) + " grains, band theta " +
                 (s.bandFromStrain.found ? std::to_string(s.bandFromStrain.inclination_deg)
                                         : std::string("none")));
  }
  writeBandTable(outputDir + "/bands.csv", summaries, o.labelName);
  const PeakPrediction peak = peakPrediction(summaries);
  writeTextAtomically(outputDir + "/peak.csv", 10, [&](std::ostream& out) {
    out << "friction_max_deg,dilatancy_max_deg,theta_mohr_coulomb_deg,theta_roscoe_deg,"
           "theta_last_band_deg\n"
        << peak.frictionMax_deg << ',' << peak.dilatancyMax_deg << ',' << peak.mohrCoulomb_deg
        << ',' << peak.roscoe_deg << ',' << peak.lastInclination_deg << '\n';
  });
  if (o.figures && summaries.size() > 0)
    writeBandInclinationFigure(outputDir + "/band_inclination.png", summaries, o.labelName);
  return summaries;
}

}  // namespace avatar
