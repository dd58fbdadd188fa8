#include "avatar/dem/analysis/station.h"

#include "avatar/dem/analysis/csv_table.h"
#include "avatar/dem/state_io.h"
#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace avatar {
namespace {

bool looksLikeCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the station file");
  std::string text;
  while (std::getline(in, text)) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    return text.find(',') != std::string::npos;
  }
  return false;
}

int64_t idAt(const CsvTable& t, std::size_t row, std::size_t column) {
  const double v = t.at(row, column);
  if (v != std::floor(v) || std::abs(v) > 9e15)
    throwFileError(t.path() + ":" + std::to_string(t.lineOf(row)), "ids must be integers");
  return static_cast<int64_t>(v);
}

Eigen::Vector3d vectorAt(const CsvTable& t, std::size_t row, const std::size_t columns[3]) {
  return {t.at(row, columns[0]), t.at(row, columns[1]), t.at(row, columns[2])};
}

template <typename Write>
void writeCsv(const std::string& path, const std::string& header, Write rows) {
  writeTextAtomically(path, 17, [&](std::ostream& out) {
    out << header << '\n';
    rows(out);
  });
}

}  // namespace

void sortById(std::vector<GrainPose>& grains, const std::string& source) {
  std::sort(grains.begin(), grains.end(),
            [](const GrainPose& a, const GrainPose& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < grains.size(); ++i)
    if (grains[i].id == grains[i - 1].id)
      throwFileError(source, "grain id " + std::to_string(grains[i].id) + " appears twice");
}

Station readStation(const std::string& path) {
  Station s;
  if (!looksLikeCsv(path)) {
    const GrainState state = readGrainState(path);
    for (std::size_t i = 0; i < state.grains.size(); ++i)
      s.grains.push_back(
          {static_cast<int64_t>(i), state.grains[i].position_m, state.grains[i].orientation});
    return s;
  }
  const CsvTable t = CsvTable::read(path);
  const std::size_t id = t.column("id");
  const std::size_t x[3] = {t.column("x_m"), t.column("y_m"), t.column("z_m")};
  const std::size_t q[4] = {t.column("qw"), t.column("qx"), t.column("qy"), t.column("qz")};
  for (std::size_t r = 0; r < t.rows(); ++r) {
    GrainPose g;
    g.id = idAt(t, r, id);
    g.centroid_m = vectorAt(t, r, x);
    g.orientation = Eigen::Quaterniond(t.at(r, q[0]), t.at(r, q[1]), t.at(r, q[2]), t.at(r, q[3]));
    if (!(g.orientation.norm() > 1e-12))
      throwFileError(path + ":" + std::to_string(t.lineOf(r)),
                     "the quaternion qw,qx,qy,qz is zero");
    g.orientation.normalize();
    s.grains.push_back(g);
  }
  if (s.grains.empty()) throwFileError(path, "no grains in the station table");
  sortById(s.grains, path);
  return s;
}

Station applyTracking(const Station& reference, const std::string& trackingPath) {
  const CsvTable t = CsvTable::read(trackingPath);
  const std::size_t id = t.column("id");
  const std::size_t tr[3] = {t.column("tx_m"), t.column("ty_m"), t.column("tz_m")};
  const std::size_t rot[3] = {t.column("rotx_rad"), t.column("roty_rad"), t.column("rotz_rad")};
  const bool hasConverged = t.has("converged");
  const std::size_t converged = hasConverged ? t.column("converged") : 0;
  std::unordered_map<int64_t, std::size_t> rowOf;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (hasConverged && t.at(r, converged) == 0.0) continue;
    if (!rowOf.emplace(idAt(t, r, id), r).second)
      throwFileError(trackingPath + ":" + std::to_string(t.lineOf(r)), "grain id repeats");
  }
  Station s;
  for (const GrainPose& g : reference.grains) {
    const auto it = rowOf.find(g.id);
    if (it == rowOf.end()) continue;
    const Eigen::Vector3d rv = vectorAt(t, it->second, rot);
    const double angle = rv.norm();
    const Eigen::Quaterniond dq = angle > 0.0
                                      ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rv / angle))
                                      : Eigen::Quaterniond::Identity();
    s.grains.push_back(
        {g.id, g.centroid_m + vectorAt(t, it->second, tr), (dq * g.orientation).normalized()});
  }
  if (s.grains.empty())
    throwFileError(trackingPath, "no tracked grain matches an id of the reference station");
  return s;
}

std::vector<StationContact> readContacts(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  const std::size_t a = t.column("a"), b = t.column("b");
  const std::size_t x[3] = {t.column("x_m"), t.column("y_m"), t.column("z_m")};
  const std::size_t n[3] = {t.column("nx"), t.column("ny"), t.column("nz")};
  const std::size_t f[3] = {t.column("fx_N"), t.column("fy_N"), t.column("fz_N")};
  const std::size_t d[3] = {t.column("dx_m"), t.column("dy_m"), t.column("dz_m")};
  std::vector<StationContact> contacts(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    StationContact& c = contacts[r];
    c.a = idAt(t, r, a);
    c.b = idAt(t, r, b);
    c.point_m = vectorAt(t, r, x);
    c.normal = vectorAt(t, r, n);
    c.force_N = vectorAt(t, r, f);
    c.branch_m = vectorAt(t, r, d);
    if (std::abs(c.normal.norm() - 1.0) > 1e-3)
      throwFileError(path + ":" + std::to_string(t.lineOf(r)),
                     "the normal nx,ny,nz must be a unit vector");
  }
  return contacts;
}

double stationMetadata(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the station file");
  std::string text;
  const std::string prefix = "# " + key + "=";
  while (std::getline(in, text)) {
    if (text.rfind("#", 0) != 0) break;  // metadata lines come before the header
    if (text.rfind(prefix, 0) == 0) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str() + prefix.size(), &end);
      if (end != text.c_str() + prefix.size() && std::isfinite(v)) return v;
      throwFileError(path, "'" + key + "' is not a number: " + text);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void writeStation(const std::string& path, const Station& station,
                  const std::vector<std::pair<std::string, double>>& metadata) {
  std::string header;
  for (const auto& [key, value] : metadata) {
    std::ostringstream line;
    line << std::setprecision(17) << "# " << key << "=" << value << "\n";
    header += line.str();
  }
  writeCsv(path, header + "id,x_m,y_m,z_m,qw,qx,qy,qz", [&](std::ostream& out) {
    for (const GrainPose& g : station.grains)
      out << g.id << ',' << g.centroid_m.x() << ',' << g.centroid_m.y() << ',' << g.centroid_m.z()
          << ',' << g.orientation.w() << ',' << g.orientation.x() << ',' << g.orientation.y() << ','
          << g.orientation.z() << '\n';
  });
}

void writeContacts(const std::string& path, const std::vector<StationContact>& contacts) {
  writeCsv(path, "a,b,x_m,y_m,z_m,nx,ny,nz,fx_N,fy_N,fz_N,dx_m,dy_m,dz_m", [&](std::ostream& out) {
    for (const StationContact& c : contacts) {
      out << c.a << ',' << c.b;
      for (const Eigen::Vector3d* v : {&c.point_m, &c.normal, &c.force_N, &c.branch_m})
        out << ',' << v->x() << ',' << v->y() << ',' << v->z();
      out << '\n';
    }
  });
}

void writeTracking(const std::string& path, const Station& reference, const Station& current) {
  std::unordered_map<int64_t, const GrainPose*> ref;
  for (const GrainPose& g : reference.grains) ref[g.id] = &g;
  writeCsv(path, "id,tx_m,ty_m,tz_m,rotx_rad,roty_rad,rotz_rad,converged", [&](std::ostream& out) {
    for (const GrainPose& g : current.grains) {
      const auto it = ref.find(g.id);
      if (it == ref.end()) continue;
      const Eigen::Vector3d t = g.centroid_m - it->second->centroid_m;
      const Eigen::AngleAxisd aa(g.orientation * it->second->orientation.conjugate());
      const Eigen::Vector3d rv = aa.angle() * aa.axis();
      out << g.id << ',' << t.x() << ',' << t.y() << ',' << t.z() << ',' << rv.x() << ',' << rv.y()
          << ',' << rv.z() << ",1\n";
    }
  });
}

}  // namespace avatar
