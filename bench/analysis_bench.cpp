// Analysis of one station pair of a specimen the size of the 2018 study (53,939 grains, 11 mm
// diameter, D50 = 0.34 mm), with a shear band and contacts, from files to the full output folder
// (tables, VTK, figures): BENCH analysis grains=N wall_s=X peak_rss_mb=X.
#include "avatar/dem/analysis/sequence_analysis.h"
#include "avatar/dem/body.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

namespace avatar::bench {
namespace {

double peakResidentMb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(1 << 20, '\n');
  }
  return 0.0;
}

// Grains on a jittered cubic lattice filling a cylinder, the first `grains` sites from the
// bottom; contacts between lattice neighbours with forces along the branch vector.
void writeSpecimen(const std::string& dir, std::size_t grains) {
  const double d = 3.4e-4, radius = 5.5e-3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.1 * d, 0.1 * d);
  std::normal_distribution<double> noise(0.0, 0.02 * d), force(1.0, 0.3);
  Station s0;
  std::map<std::array<int, 3>, int64_t> site;
  const int across = int(radius / d);
  for (int k = 0; s0.grains.size() < grains; ++k)
    for (int i = -across; i <= across && s0.grains.size() < grains; ++i)
      for (int j = -across; j <= across && s0.grains.size() < grains; ++j) {
        if ((i * i + j * j) * d * d > (radius - 0.5 * d) * (radius - 0.5 * d)) continue;
        const int64_t id = int64_t(s0.grains.size());
        site[{i, j, k}] = id;
        s0.grains.push_back(
            {id,
             d * Eigen::Vector3d(i, j, k) + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)),
             randomOrientation(rng)});
      }
  const double height = s0.grains.back().centroid_m.z();
  // A band through the middle at 50 degrees (so that it ends on the membrane, not the platens),
  // 10 D50 thick, sheared by 1 D50, over a 1 % axial compression of the whole specimen.
  const double theta = 50 * M_PI / 180;
  const Eigen::Vector3d n(std::sin(theta), 0, std::cos(theta)),
      m(std::cos(theta), 0, -std::sin(theta));
  const Eigen::Vector3d centre(0, 0, 0.5 * height);
  Station s1 = s0;
  for (GrainPose& g : s1.grains) {
    const double ramp = std::clamp((n.dot(g.centroid_m - centre) + 5 * d) / (10 * d), 0.0, 1.0);
    const bool inside = ramp > 0 && ramp < 1;
    g.centroid_m += d * ramp * m -
                    0.01 * (g.centroid_m.z() - 0.5 * height) * Eigen::Vector3d::UnitZ() +
                    Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const double angle = inside ? 0.05 : 0.005;
    g.orientation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, n.cross(m))) * g.orientation).normalized();
  }
  for (const auto& [key, a] : site)
    for (int axis = 0; axis < 3; ++axis) {
      std::array<int, 3> next = key;
      ++next[axis];
      const auto it = site.find(next);
      if (it == site.end()) continue;
      const Eigen::Vector3d branch = s1.grains[a].centroid_m - s1.grains[it->second].centroid_m;
      const Eigen::Vector3d u = branch.normalized();
      s1.contacts.push_back({a, it->second,
                             0.5 * (s1.grains[a].centroid_m + s1.grains[it->second].centroid_m), u,
                             std::abs(force(rng)) * 0.01 * u, branch});
    }
  writeStation(dir + "/station_0000.csv", s0);
  writeStation(dir + "/station_0001.csv", s1);
  writeContacts(dir + "/contacts_0001.csv", s1.contacts);
}

}  // namespace

void runAnalysisSuite(std::size_t grains) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "avatar-bench-analysis").string();
  std::filesystem::create_directories(dir);
  writeSpecimen(dir, grains);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Station> stations = {readStation(dir + "/station_0000.csv"),
                                   readStation(dir + "/station_0001.csv")};
  stations[1].contacts = readContacts(dir + "/contacts_0001.csv");
  SequenceOptions o;
  o.analysis.grainDiameter_m = 3.4e-4;
  const std::vector<PairSummary> pairs = analyzeSequence(stations, o, dir + "/out");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "BENCH analysis grains=%zu wall_s=%.2f peak_rss_mb=%.0f contacts=%zu theta_strain_deg=%.2f "
      "thickness_d50=%.2f\n",
      pairs[0].grains, wall, peakResidentMb(), stations[1].contacts.size(),
      pairs[0].bandFromStrain.inclination_deg, pairs[0].thickness_m / 3.4e-4);
}

}  // namespace avatar::bench
