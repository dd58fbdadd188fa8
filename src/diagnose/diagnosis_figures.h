// The diagnosis's figures: per test, the measured curves against the baseline's and the named
// (or best) candidate's predictions: stress ratio and volumetric strain against axial strain.
#pragma once

#include "avatar/dem/diagnose/diagnosis.h"

#include <string>
#include <vector>

namespace avatar {

/// Writes `<dir>/<test>_stress_ratio.png` and `<dir>/<test>_volumetric_strain.png` per test.
void writeDiagnosisFigures(const std::string& dir, const std::vector<MeasuredTest>& tests,
                           const Diagnosis& diagnosis);

}  // namespace avatar
