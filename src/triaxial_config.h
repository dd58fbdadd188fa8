// The triaxial run's parameters as a config file: `key = value` lines (SI units in the names),
// `#` comments; unknown keys, bad numbers and impossible values are refused naming the line.
#pragma once

#include "avatar/dem/membrane_triaxial.h"
#include "avatar/dem/rigid_triaxial.h"

#include <iosfwd>
#include <string>

namespace avatar {

struct TriaxialConfig {
  std::string form = "rigid";       ///< rigid | membrane (flexible membrane, tilting platen)
  std::string shape = "irregular";  ///< irregular | sphere
  /// A given specimen instead of a generated one: a state file (avatar id, position, quaternion
  /// per grain; state_io.h) and a folder of avatars ID.vdb or ID.txt (morphology, voxel size
  /// avatarsVoxel_m). Relative paths are taken from the config file's folder.
  std::string stateFile, avatarsDir;
  double avatarsVoxel_m = 0.0;
  std::size_t shapes = 8;  ///< distinct avatars in the library
  double d50_m = 3.4e-4;   ///< equivalent diameter of the grains
  double voxelsPerDiameter = 12.0;
  double density_kg_m3 = 2650.0;
  double axialStrain = 0.10;         ///< loading stops here
  double targetPorosity = 0.0;       ///< > 0: compaction friction bisected to reach it
  double outputEveryStrain = 0.01;   ///< a VTK file and a progress line each time
  double sceneVdbEveryStrain = 0.0;  ///< a scene .vdb each time (0: none; they are large)
  double sceneVoxel_m = 0.0;         ///< scene voxel size; 0: D50 / 8
  RigidTriaxialOptions triaxial;     ///< grains, pressure, rates, contact parameters
  MembraneTriaxialOptions membrane = publishedMembraneOptions();  ///< form = membrane
  double platenTilts = 1.0;  ///< membrane form: 1 the platen may tilt, 0 it may not
  TriaxialConfig();
};

/// Reads a config; throws "<path>:<line>: <what>" naming the key and the fix.
TriaxialConfig readTriaxialConfig(const std::string& path);
/// Every key with its value, in the config format (the defaults, or what a run used).
void writeTriaxialConfig(std::ostream& out, const TriaxialConfig& config);

}  // namespace avatar
