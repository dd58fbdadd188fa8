#include "avatar/dem/triaxial_config.h"

#include "avatar/vdb/atomic_file.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

namespace avatar {
namespace {

/// One key: how to set it from text and how to print it.
struct Key {
  std::function<void(double)> set;
  std::function<double()> get;
  bool positive;  ///< > 0 (else >= 0)
  bool integer;
};

std::map<std::string, Key> keys(TriaxialConfig& c) {
  RigidTriaxialOptions& t = c.triaxial;
  auto real = [](double& v, bool positive) {
    return Key{[&v](double x) { v = x; }, [&v] { return v; }, positive, false};
  };
  auto count = [](std::size_t& v) {
    return Key{[&v](double x) { v = std::size_t(x); }, [&v] { return double(v); }, true, true};
  };
  return {
      {"grains", count(t.grains)},
      {"grains_across", count(t.grainsAcross)},
      {"shapes", count(c.shapes)},
      {"d50_m", real(c.d50_m, true)},
      {"voxels_per_diameter", real(c.voxelsPerDiameter, true)},
      {"density_kg_m3", real(c.density_kg_m3, true)},
      {"cell_pressure_Pa", real(t.cellPressure_Pa, true)},
      {"axial_strain", real(c.axialStrain, true)},
      {"target_porosity", real(c.targetPorosity, false)},
      {"axial_strain_rate_1_s", real(t.axialStrainRate_1_s, true)},
      {"output_every_strain", real(c.outputEveryStrain, true)},
      {"scene_vdb_every_strain", real(c.sceneVdbEveryStrain, false)},
      {"scene_voxel_m", real(c.sceneVoxel_m, false)},
      {"avatars_voxel_m", real(c.avatarsVoxel_m, false)},
      {"normal_stiffness_N_m", real(t.contact.normalStiffness_N_m, true)},
      {"shear_stiffness_N_m", real(t.contact.shearStiffness_N_m, false)},
      {"friction", real(t.contact.friction, false)},
      {"compaction_friction", real(t.compactionFriction, false)},
      {"max_wall_speed_m_s", real(t.maxWallSpeed_m_s, true)},
      {"servo_gain", real(t.servoGain, true)},
      {"damping", real(t.damping, false)},
      // The realistic form (form = membrane): 0 for a length or a bond stiffness = scaled from the
      // published one.
      {"membrane_sphere_radius_m", real(c.membrane.sphereRadius_m, false)},
      {"membrane_bond_normal_N_m", real(c.membrane.bondNormal_N_m, false)},
      {"membrane_bond_shear_N_m", real(c.membrane.bondShear_N_m, false)},
      {"membrane_density_kg_m3", real(c.membrane.membraneDensity_kg_m3, true)},
      {"membrane_normal_stiffness_N_m", real(c.membrane.membraneContact.normalStiffness_N_m, true)},
      {"platen_radius_m", real(c.membrane.platen.radius_m, false)},
      {"platen_height_m", real(c.membrane.platen.height_m, false)},
      {"platen_density_kg_m3", real(c.membrane.platen.density_kg_m3, true)},
      {"platen_normal_stiffness_N_m", real(c.membrane.platenContact.normalStiffness_N_m, true)},
      {"platen_shear_stiffness_N_m", real(c.membrane.platenContact.shearStiffness_N_m, false)},
      {"platen_friction", real(c.membrane.platenContact.friction, false)},
      {"platen_tilts", real(c.platenTilts, false)},
  };
}

}  // namespace

TriaxialConfig::TriaxialConfig() {
  triaxial.grains = 300;
  triaxial.grainsAcross = 7;
  triaxial.contact.normalStiffness_N_m = 1e4;
  triaxial.contact.shearStiffness_N_m = 1e4;
  triaxial.contact.friction = 0.5;
  triaxial.maxWallSpeed_m_s = 0.1;
  triaxial.servoGain = 2.0;
  // 5 /s keeps the inertial number near 3e-4 for 0.34 mm grains at 100 kPa (quasi-static < 1e-3)
  // and reaches 10 % strain in 20 ms of simulated time.
  triaxial.axialStrainRate_1_s = 5.0;
  triaxial.compactionFriction = 0.5;  // as loading: a loose specimen; 0 packs it dense
}

TriaxialConfig readTriaxialConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open triaxial config");
  TriaxialConfig c;
  std::map<std::string, Key> known = keys(c);
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string where = path + ":" + std::to_string(line);
    const std::size_t hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream words(text);
    std::string key, eq, value, extra;
    if (!(words >> key)) continue;
    if (!(words >> eq >> value) || eq != "=" || (words >> extra))
      throwFileError(where, "expected 'key = value', got '" + text + "'");
    if (key == "state_file" || key == "avatars_dir") {
      // Relative to the config's folder, so a config and its specimen travel together.
      std::string resolved = value;
      const std::size_t slash = path.find_last_of('/');
      if (value[0] != '/' && slash != std::string::npos)
        resolved = path.substr(0, slash + 1) + value;
      (key == "state_file" ? c.stateFile : c.avatarsDir) = resolved;
      continue;
    }
    if (key == "form") {
      if (value != "rigid" && value != "membrane")
        throwFileError(where,
                       "form must be rigid (rigid walls) or membrane (flexible membrane "
                       "and tilting platen)");
      c.form = value;
      continue;
    }
    if (key == "shape") {
      if (value != "irregular" && value != "sphere")
        throwFileError(where, "shape must be irregular or sphere");
      c.shape = value;
      continue;
    }
    const auto it = known.find(key);
    if (it == known.end()) {
      std::string list = "form, shape, state_file, avatars_dir";
      for (const auto& kv : known) list += ", " + kv.first;
      throwFileError(where, "unknown key '" + key + "' (known: " + list + ")");
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(v))
      throwFileError(
          where, key + ": '" + value + "' is not a number (SI units, as the key's suffix says)");
    if (v < 0.0 || (it->second.positive && v == 0.0))
      throwFileError(where, key + " = " + value +
                                (it->second.positive ? " must be positive" : " must be >= 0"));
    if (it->second.integer && v != std::floor(v))
      throwFileError(where, key + " must be a whole number");
    it->second.set(v);
  }
  if (c.axialStrain >= 0.5)
    throwFileError(path, "axial_strain must be below 0.5 (a strain, not a percentage)");
  if (c.triaxial.grains < 10) throwFileError(path, "grains: at least 10");
  if (c.triaxial.contact.friction > 10.0)
    throwFileError(path, "friction: a coefficient, not an angle");
  if (c.platenTilts != 0.0 && c.platenTilts != 1.0)
    throwFileError(path, "platen_tilts: 1 (the platen may tilt about the ram tip) or 0");
  c.membrane.platenTilts = c.platenTilts != 0.0;
  if (c.targetPorosity != 0.0 && (c.targetPorosity < 0.25 || c.targetPorosity > 0.65))
    throwFileError(path,
                   "target_porosity must lie between 0.25 and 0.65 (a fraction of the "
                   "volume; granular packings are not denser or looser than that)");
  if (c.targetPorosity != 0.0 && !c.stateFile.empty())
    throwFileError(path, "target_porosity applies to generated specimens, not to a state_file");
  if (c.form == "membrane" && c.stateFile.empty() && c.triaxial.grainsAcross < 5)
    throwFileError(path,
                   "grains_across must be at least 5 for form = membrane (a narrower "
                   "specimen has too few membrane spheres around it)");
  if (c.stateFile.empty() != c.avatarsDir.empty())
    throwFileError(path, "state_file and avatars_dir go together (a given specimen needs both)");
  return c;
}

void writeTriaxialConfig(std::ostream& out, const TriaxialConfig& config) {
  TriaxialConfig copy = config;
  out << "form = " << copy.form << "\nshape = " << copy.shape << "\n" << std::setprecision(9);
  if (!copy.stateFile.empty())
    out << "state_file = " << copy.stateFile << "\navatars_dir = " << copy.avatarsDir << "\n";
  for (const auto& kv : keys(copy)) out << kv.first << " = " << kv.second.get() << "\n";
}

}  // namespace avatar
