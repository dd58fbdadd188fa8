#include "avatar/dem/state_io.h"

#include "avatar/vdb/atomic_file.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace avatar {
namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throwFileError(path + ":" + std::to_string(line), what);
}

}  // namespace

GrainState readGrainState(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open state file");
  GrainState state;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream words(text);
    std::string first;
    if (!(words >> first) || first[0] == '#') continue;
    if (first == "cell") {
      if (!state.grains.empty() || state.periodicCell_m)
        fail(path, line, "'cell' must be the first line");
      Eigen::Vector3d c;
      if (!(words >> c.x() >> c.y() >> c.z()) || !c.allFinite() || !(c.minCoeff() > 0.0))
        fail(path, line, "cell needs three positive side lengths in metres: cell LX LY LZ");
      state.periodicCell_m = c;
      continue;
    }
    GrainPlacement g;
    g.avatarId = first;
    double w, x, y, z;
    if (!(words >> g.position_m.x() >> g.position_m.y() >> g.position_m.z() >> w >> x >> y >> z))
      fail(path, line, "expected: avatar_id x y z qw qx qy qz (metres, unit quaternion)");
    std::string extra;
    if (words >> extra) fail(path, line, "unexpected '" + extra + "' after the quaternion");
    g.orientation = Eigen::Quaterniond(w, x, y, z);
    if (!g.position_m.allFinite() || !g.orientation.coeffs().allFinite() ||
        !(g.orientation.norm() > 1e-12))
      fail(path, line, "position must be finite and the quaternion non-zero");
    g.orientation.normalize();
    state.grains.push_back(g);
  }
  if (state.grains.empty()) throwFileError(path, "no grains in the state file");
  return state;
}

void writeGrainState(const std::string& path, const GrainState& state) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << std::setprecision(17);
    if (state.periodicCell_m)
      out << "cell " << state.periodicCell_m->x() << " " << state.periodicCell_m->y() << " "
          << state.periodicCell_m->z() << "\n";
    for (const GrainPlacement& g : state.grains) {
      const Eigen::Quaterniond& q = g.orientation;
      out << g.avatarId << " " << g.position_m.x() << " " << g.position_m.y() << " "
          << g.position_m.z() << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z()
          << "\n";
    }
    out.close();
    if (!out) throwFileError(tmp, "write failed");
  });
}

}  // namespace avatar
