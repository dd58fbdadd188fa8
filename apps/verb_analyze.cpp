// avatar analyze: a sequence of load stations (LS-DEM output or image tracking) analysed pair by
// pair: rotations, local strain, shear band, stress from contacts, fabric (sequence_analysis.h).
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/analysis/sequence_analysis.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace avatar::cli {
namespace {

// The contacts that go with a station: contacts_X.csv beside station_X.csv.
std::string contactsBeside(const std::string& stationPath) {
  const std::filesystem::path p(stationPath);
  const std::string name = p.filename().string();
  const std::size_t at = name.find("station");
  if (at == std::string::npos) return "";
  std::string contacts = name;
  contacts.replace(at, 7, "contacts");
  const std::filesystem::path candidate = p.parent_path() / contacts;
  return std::filesystem::exists(candidate) ? candidate.string() : "";
}

std::vector<double> parseLabels(const std::string& text) {
  std::vector<double> labels;
  std::istringstream in(text);
  std::string word;
  while (std::getline(in, word, ',')) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (word.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError("--labels: '" + word +
                       "' is not a number (give one per station, comma-separated)");
    labels.push_back(v);
  }
  return labels;
}

}  // namespace

int runAnalyze(int argc, char** argv) {
  const Args args(argc, argv, 2, {"tracking", "no-figures"});
  const std::vector<std::string>& files = args.positional();
  if (files.size() < 2)
    throw UsageError("give at least two station files (station CSV or DEM state files), in order");
  const std::string dir = args.text("o");
  SequenceOptions o;
  // D50 and the volume default to estimates from the centroids (the median Delaunay edge, the
  // hull of the centroids); give them when known.
  o.analysis.grainDiameter_m = args.has("d50") ? args.number("d50", "metres", true) : 0.0;
  o.analysis.volume_m3 = args.has("volume") ? args.number("volume", "m^3", true) : 0.0;
  o.analysis.outlierSigmas = args.number("sigmas", "standard deviations", true, 2.0);
  o.analysis.bandThickness_D50 = args.number("band-thickness", "D50", true, 10.0);
  o.analysis.roseBins = int(args.number("rose-bins", "bins", true, 200.0));
  const std::string axis = args.text("axis", "z");
  if (axis != "x" && axis != "y" && axis != "z") throw UsageError("--axis must be x, y or z");
  o.analysis.loadingAxis = Eigen::Vector3d::Unit(axis[0] - 'x');
  o.figures = !args.has("no-figures");
  if (args.has("band-point") || args.has("band-normal")) {
    const std::vector<double> p = args.numbers("band-point", 3, "metres");
    const std::vector<double> n = args.numbers("band-normal", 3, "unit vector");
    BandPlane given;
    given.found = true;
    given.point_m = Eigen::Vector3d(p[0], p[1], p[2]);
    given.normal = Eigen::Vector3d(n[0], n[1], n[2]);
    if (!(given.normal.norm() > 0)) throw UsageError("--band-normal must not be zero");
    o.analysis.givenBand = given;
  }
  o.progress = [](const std::string& line) { std::cerr << line << "\n"; };

  // Stations: every file read, or with --tracking the first as the reference and the rest as
  // tracking tables relative to it (imaging's `track` output).
  std::vector<Station> stations;
  stations.push_back(readStation(files[0]));
  for (std::size_t k = 1; k < files.size(); ++k)
    stations.push_back(args.has("tracking") ? applyTracking(stations[0], files[k])
                                            : readStation(files[k]));
  bool allLabelled = true;
  std::vector<double> recorded;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string contacts = contactsBeside(files[k]);
    if (!contacts.empty()) stations[k].contacts = readContacts(contacts);
    recorded.push_back(stationMetadata(files[k], "axial_strain"));
    allLabelled = allLabelled && std::isfinite(recorded.back());
  }
  if (args.has("labels")) {
    o.labels = parseLabels(args.text("labels"));
    o.labelName = args.text("label-name", "label");
  } else if (allLabelled) {
    o.labels = recorded;
    o.labelName = "axial_strain";
  }
  const std::vector<PairSummary> pairs = analyzeSequence(stations, o, dir);
  for (const PairSummary& p : pairs)
    std::printf(
        "ANALYSIS pair=%zu_%zu grains=%zu theta_strain_deg=%.2f phi_strain_deg=%.1f "
        "theta_rotation_deg=%.2f thickness_d50=%.2f roscoe_deg=%.2f mohr_coulomb_deg=%.2f\n",
        p.from, p.to, p.grains, p.bandFromStrain.found ? p.bandFromStrain.inclination_deg : NAN,
        p.bandFromStrain.found ? p.bandFromStrain.orientation_deg : NAN,
        p.bandFromRotation.found ? p.bandFromRotation.inclination_deg : NAN,
        p.thickness_m / p.grainDiameter_m, p.roscoe_deg, p.hasContacts ? p.mohrCoulomb_deg : NAN);
  const PeakPrediction peak = peakPrediction(pairs);
  std::printf(
      "ANALYSIS_PEAK friction_max_deg=%.2f dilatancy_max_deg=%.2f theta_mohr_coulomb_deg=%.2f "
      "theta_roscoe_deg=%.2f theta_last_band_deg=%.2f\n",
      peak.frictionMax_deg, peak.dilatancyMax_deg, peak.mohrCoulomb_deg, peak.roscoe_deg,
      peak.lastInclination_deg);
  return 0;
}

}  // namespace avatar::cli
