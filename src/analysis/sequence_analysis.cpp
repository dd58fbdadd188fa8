#include "avatar/dem/analysis/sequence_analysis.h"

#include "avatar/dem/analysis/analysis_figures.h"
#include "avatar/dem/analysis/analysis_tables.h"
#include "avatar/dem/plot/charts.h"
#include "avatar/vdb/atomic_file.h"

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
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << std::setprecision(10) << "from,to," << labelName << "_from," << labelName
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
    if (!out) throwFileError(path, "write failed (disk full?)");
  });
}

}  // namespace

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
  if (o.figures && summaries.size() > 0)
    writeBandInclinationFigure(outputDir + "/band_inclination.png", summaries, o.labelName);
  return summaries;
}

}  // namespace avatar
