// Measured drained triaxial tests, read into one form: curves in SI and this tool's conventions
// (strains as fractions, compression positive axially, volumetric strain positive = dilation as
// in curves.csv, stresses in Pa) and the test's initial state. Two inputs: the Karlsruhe fine
// sand database's .dat files (Wichtmann and Triantafyllidis 2016) and a plain CSV with named
// columns whose names carry their units.
#pragma once

#include "avatar/dem/rigid_triaxial.h"

#include <string>
#include <vector>

namespace avatar {

/// The specimen's radius over its height at the end of a test (bulging): from imaging, or a
/// simulation's membrane. Heights ascending; empty: not observed (a simulation without one
/// deforms uniformly: a periodic cell, rigid walls).
struct RadiusProfile {
  std::vector<double> height_m, radius_m;
  std::size_t size() const { return height_m.size(); }
};

/// One test's curves, all the same length, ordered by axial strain, and the optional richer
/// observations beside them.
struct TriaxialCurves {
  std::vector<double> axialStrain;       ///< 1 - H / H0
  std::vector<double> volumetricStrain;  ///< (V - V0) / V0, positive = dilation
  std::vector<double> stressRatio;       ///< sigma1 / sigma3
  std::vector<double> q_Pa, p_Pa;        ///< sigma1 - sigma3, (sigma1 + 2 sigma3) / 3
  /// The loading platen's tilt per point (rad, its magnitude), or empty: not observed (in a
  /// simulation: a platen that cannot tilt, tilt 0).
  std::vector<double> platenTilt_rad;
  RadiusProfile finalRadius;  ///< at the last point
  /// Per grain, its rotation angle from the first point to the last (rad): image tracking
  /// between two load stations (avatar track's kinematics.csv), or a simulation's grains;
  /// empty: not observed.
  std::vector<double> grainRotation_rad;
  std::size_t size() const { return axialStrain.size(); }
};

struct MeasuredTest {
  std::string id;    ///< the file's stem (TMD7) unless the file names one
  std::string path;  ///< where it was read from
  TriaxialCurves curves;
  double voidRatio0 = 0.0;       ///< at the start of axial loading
  double porosity0 = 0.0;        ///< e0 / (1 + e0)
  double cellPressure_Pa = 0.0;  ///< sigma3, held constant in a drained test
};

/// A KFSDB .dat file: line 1 column names, line 2 units, then whitespace-separated rows of
/// eps1 [%], epsv [%] (positive = contraction), eps3 [%], epsq [%], void ratio [-], q [kPa],
/// p [kPa], eta [-]. The units line is checked (a file in other units is refused naming the
/// column); sigma3 = p - q / 3 (its median over the test); e0 from the first row.
MeasuredTest readKfsdbTest(const std::string& path);

/// A CSV: columns axial_strain and volumetric_strain (fractions; _pct for percent), and
/// either q_Pa and p_Pa (or q_kPa, p_kPa) or stress_ratio with sigma3_Pa / cell pressure;
/// metadata lines before the header (`# key=value`): void_ratio0 or porosity0, and
/// cell_pressure_Pa (needed with stress_ratio alone). The id is the file's stem.
/// Volumetric strain may be given as volumetric_strain_compression (positive = contraction).
/// Optional column: platen_tilt_rad (or platen_tilt_deg), the loading platen's tilt.
MeasuredTest readMeasuredCsv(const std::string& path);

/// By extension: .dat -> readKfsdbTest, anything else -> readMeasuredCsv.
MeasuredTest readMeasuredTest(const std::string& path);

/// The curves of a simulated test (TriaxialRun / runTriaxialCurves), the platen's tilt included.
TriaxialCurves curvesOf(const std::vector<TriaxialPoint>& points);

/// A "measured" test made by a simulation (the hidden-mechanism tests and benches): its initial
/// state and the simulated curves with Gaussian measurement noise of standard deviation
/// `ratioNoise` on the stress ratio and `volumeNoise` on the volumetric strain (std::mt19937
/// seeded with `noiseSeed`, one draw each per point in that order).
MeasuredTest simulatedMeasurement(const std::string& id, double porosity0, double cellPressure_Pa,
                                  TriaxialCurves curves, uint32_t noiseSeed,
                                  double ratioNoise = 0.01, double volumeNoise = 5e-5);

/// Refuses curves a feature cannot be read from, naming `what` (file or test): fewer than 10
/// points, non-finite values, an axial strain that never grows, non-positive stresses.
void checkCurves(const TriaxialCurves& curves, const std::string& what);

}  // namespace avatar
