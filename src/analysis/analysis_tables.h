// The per-pair output tables of an analysis (CSV and VTK point data); see sequence_analysis.h.
#pragma once

#include "avatar/dem/analysis/station_pair_analysis.h"

#include <string>
#include <vector>

namespace avatar {

/// `cumulativeRotation_rad`: per grain of `a.increments` (NaN where unknown).
void writeGrainTable(const std::string& path, const PairAnalysis& a,
                     const std::vector<double>& cumulativeRotation_rad);
void writeGrainVtk(const std::string& path, const PairAnalysis& a,
                   const std::vector<double>& cumulativeRotation_rad);
void writeProfileTable(const std::string& path, const PairAnalysis& a);
void writeStressTable(const std::string& path, const PairAnalysis& a);
void writeRoseTable(const std::string& path, const PairAnalysis& a,
                    const EqualAreaHemisphere& bins);

}  // namespace avatar
