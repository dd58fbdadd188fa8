// Where a triaxial run stands, beside the simulation's own checkpoint, so that `avatar triaxial
// --resume` continues it: the phase counters, the loading reference and, in the membrane form,
// the membrane's and platen's geometry and motion. Text, `key values...` per line, 17 digits.
#pragma once

#include "avatar/dem/membrane_triaxial.h"

#include <optional>
#include <string>

namespace avatar {

struct TriaxialProgress {
  std::string form = "rigid";
  std::size_t loadingSteps = 0, isotropicSteps = 0;
  double porosity0 = 0.0, nextOutput = 0.0, nextScene = 0.0, compactionFriction = 0.0;
  double h0_m = 0.0, v0_m3 = 0.0;          ///< rigid form's loading reference
  std::optional<MembraneResume> membrane;  ///< membrane form
};

/// Written atomically; throws naming the file on failure.
void writeTriaxialProgress(const std::string& path, const TriaxialProgress& progress);
/// Throws "<path>:<line>: <what>" for a malformed or missing entry.
TriaxialProgress readTriaxialProgress(const std::string& path);

}  // namespace avatar
