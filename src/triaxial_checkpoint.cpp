#include "avatar/dem/triaxial_checkpoint.h"

#include "avatar/vdb/atomic_file.h"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

namespace avatar {
namespace {

void put(std::ostream& out, const std::string& key, std::initializer_list<double> values) {
  out << key;
  for (double v : values) out << ' ' << v;
  out << '\n';
}

}  // namespace

void writeTriaxialProgress(const std::string& path, const TriaxialProgress& p) {
  writeTextAtomically(path, 17, [&](std::ostream& out) {
    out << "# avatar triaxial progress (resume with --resume)\n"
        << "form " << p.form << '\n';
    put(out, "loading_steps", {double(p.loadingSteps)});
    put(out, "isotropic_steps", {double(p.isotropicSteps)});
    put(out, "porosity0", {p.porosity0});
    put(out, "next_output", {p.nextOutput});
    put(out, "next_scene", {p.nextScene});
    put(out, "compaction_friction", {p.compactionFriction});
    put(out, "reference", {p.h0_m, p.v0_m3});
    if (p.membrane) {
      const MembraneResume& m = *p.membrane;
      const MembraneOptions& o = m.membrane;
      put(out, "membrane",
          {o.axisPoint_m.x(), o.axisPoint_m.y(), o.axisPoint_m.z(), o.radius_m, o.bottom_m, o.top_m,
           o.sphereRadius_m, o.bondNormal_N_m, o.bondShear_N_m, o.density_kg_m3,
           o.nestingGrainDiameter_m});
      put(out, "platen",
          {m.platen.radius_m, m.platen.height_m, m.platen.density_kg_m3, m.platen.damping});
      const TiltingPlaten::State& s = m.platenState;
      put(out, "platen_start_face",
          {m.platenStartFace_m.x(), m.platenStartFace_m.y(), m.platenStartFace_m.z()});
      put(out, "platen_tip", {s.tip_m.x(), s.tip_m.y(), s.tip_m.z()});
      put(out, "platen_omega", {s.omega_rad_s.x(), s.omega_rad_s.y(), s.omega_rad_s.z()});
      put(out, "platen_ram", {s.ramVelocity_m_s.x(), s.ramVelocity_m_s.y(), s.ramVelocity_m_s.z()});
      put(out, "platen_rotation", {s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()});
      put(out, "membrane_reference", {m.h0_m, m.v0_m3});
    }
  });
}

TriaxialProgress readTriaxialProgress(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open (no checkpoint to resume from in this folder)");
  std::map<std::string, std::vector<double>> values;
  TriaxialProgress p;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream words(text);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    if (key == "form") {
      words >> p.form;
      continue;
    }
    std::vector<double> v;
    double x;
    while (words >> x) v.push_back(x);
    if (!words.eof())
      throwFileError(path + ":" + std::to_string(line), "'" + key + "': values must be numbers");
    values[key] = v;
  }
  auto get = [&](const std::string& key, std::size_t n) {
    const auto it = values.find(key);
    if (it == values.end() || it->second.size() != n)
      throwFileError(path, "'" + key + "' is missing or does not have " + std::to_string(n) +
                               " values (a checkpoint from another version?)");
    return it->second;
  };
  p.loadingSteps = std::size_t(get("loading_steps", 1)[0]);
  p.isotropicSteps = std::size_t(get("isotropic_steps", 1)[0]);
  p.porosity0 = get("porosity0", 1)[0];
  p.nextOutput = get("next_output", 1)[0];
  p.nextScene = get("next_scene", 1)[0];
  p.compactionFriction = get("compaction_friction", 1)[0];
  const std::vector<double> ref = get("reference", 2);
  p.h0_m = ref[0];
  p.v0_m3 = ref[1];
  if (p.form == "membrane") {
    MembraneResume m;
    const std::vector<double> o = get("membrane", 11);
    m.membrane.axisPoint_m = Eigen::Vector3d(o[0], o[1], o[2]);
    m.membrane.radius_m = o[3];
    m.membrane.bottom_m = o[4];
    m.membrane.top_m = o[5];
    m.membrane.sphereRadius_m = o[6];
    m.membrane.bondNormal_N_m = o[7];
    m.membrane.bondShear_N_m = o[8];
    m.membrane.density_kg_m3 = o[9];
    m.membrane.nestingGrainDiameter_m = o[10];
    const std::vector<double> pl = get("platen", 4);
    m.platen.radius_m = pl[0];
    m.platen.height_m = pl[1];
    m.platen.density_kg_m3 = pl[2];
    m.platen.damping = pl[3];
    auto vec = [&](const std::string& key) {
      const std::vector<double> v = get(key, 3);
      return Eigen::Vector3d(v[0], v[1], v[2]);
    };
    m.platenStartFace_m = vec("platen_start_face");
    m.platenState.tip_m = vec("platen_tip");
    m.platenState.omega_rad_s = vec("platen_omega");
    m.platenState.ramVelocity_m_s = vec("platen_ram");
    const std::vector<double> q = get("platen_rotation", 4);
    m.platenState.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const std::vector<double> mr = get("membrane_reference", 2);
    m.h0_m = mr[0];
    m.v0_m3 = mr[1];
    p.membrane = m;
  } else if (p.form != "rigid") {
    throwFileError(path, "form must be rigid or membrane, got '" + p.form + "'");
  }
  return p;
}

}  // namespace avatar
