// The figures of an analysis (PNG): strain and rotation maps on the slice through the band that
// contains the loading axis and the band's normal, profiles across the band, force roses inside
// and outside it, the fabric hemisphere, and the band inclination over the sequence.
#pragma once

#include "avatar/dem/analysis/sequence_analysis.h"

#include <string>
#include <vector>

namespace avatar {

/// Writes strain_map.png, rotation_map.png, profile_strain.png, profile_rotation.png and, with
/// contacts, rose_forces_band.png, rose_forces_outside.png and fabric_hemisphere.png into `dir`.
void writePairFigures(const std::string& dir, const PairAnalysis& a, const AnalysisOptions& o,
                      const EqualAreaHemisphere& bins, const std::string& title);

/// band_inclination.png: theta from strain and from rotation outliers, and the Mohr-Coulomb and
/// Roscoe predictions, against the pairs' end labels.
void writeBandInclinationFigure(const std::string& path, const std::vector<PairSummary>& pairs,
                                const std::string& labelName);

}  // namespace avatar
