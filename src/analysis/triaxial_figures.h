// The two plots every triaxial paper shows: stress ratio sigma1/sigma3 and volumetric strain
// (positive = dilation) against axial strain, as PNG.
#pragma once

#include "avatar/dem/rigid_triaxial.h"

#include <string>
#include <vector>

namespace avatar {

/// Writes stress_ratio.png and volumetric_strain.png into `dir`; `title` heads both.
void writeTriaxialCurvePlots(const std::string& dir, const std::vector<TriaxialPoint>& rows,
                             const std::string& title);

}  // namespace avatar
