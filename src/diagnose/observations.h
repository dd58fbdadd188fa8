// The richer observations a diagnosis compares where a test has them (issue: model discrepancy):
// the loading platen's tilt over the test, the specimen's final radius profile (its bulging)
// and the grains' rotations over the test (image tracking). They tell apart mechanisms whose
// stress-strain curves are alike: a membrane bulges the specimen, a tilting platen tilts and
// shears it to one side, rolling resistance holds the grains' rotations back. A model that
// cannot show the first two (a periodic cell, rigid walls) predicts none: tilt 0 and a uniform
// radius; every LS-DEM form gives its grains' rotations.
#pragma once

#include "avatar/dem/diagnose/measured_test.h"

#include <string>
#include <vector>

namespace avatar {

/// A radius profile CSV: columns height_m (or z_m) and radius_m, or the same in _mm; at least
/// 3 rows, sorted here by height. Refused naming the file: a non-positive or non-finite radius,
/// heights that do not span a range.
RadiusProfile readRadiusProfile(const std::string& path);

/// The radii over their mean at `points` heights evenly over the profile's range (linear
/// interpolation): the shape without the size, which the initial state already sets.
std::vector<double> normalisedProfile(const RadiusProfile& profile, std::size_t points = 61);

/// Mean radius over the middle third of the height over that of the end sixths, less 1: 0 for
/// a uniform radius (an empty profile: uniform), > 0 for a barrel.
double radiusBulging(const RadiusProfile& profile);

/// The platen's tilt at the end: the mean of |tilt| over the last `fraction` of [start, end]
/// of the axial strain (as the critical state is read). NaN without a tilt curve.
double finalPlatenTilt(const TriaxialCurves& curves, double start, double end, double fraction);

/// The realisations' mean profile: each one's radius at the same fractions of its height
/// range, at the first's heights (empty unless every realisation has one).
RadiusProfile meanProfile(const std::vector<RadiusProfile>& realisations);

/// Error terms beside the curve error's, as it normalises its own: the RMS difference over the
/// measured quantity's range, floored (a measured platen that hardly tilts would divide by
/// zero) at 0.01 rad for the tilt and at 0.01 for the normalised radius. An unobserved
/// simulated quantity counts as none (tilt 0, a uniform radius).
double platenTiltError(const TriaxialCurves& measured, const TriaxialCurves& simulated,
                       double start, double end, double gridStep);
double radiusProfileError(const RadiusProfile& measured, const RadiusProfile& simulated);

/// A kinematics CSV (avatar track's kinematics.csv, or any table with rotx_rad, roty_rad,
/// rotz_rad: the rotation vector of each grain between two stations; rows with converged = 0
/// dropped): each grain's rotation angle, its norm. At least 5 grains.
std::vector<double> readGrainRotations(const std::string& path);
/// The q-quantile (0 <= q <= 1, linear between order statistics) of `values` (non-empty).
double quantile(std::vector<double> values, double q);
/// The rotations' distributions compared: the RMS difference of their deciles (10 % to 90 %)
/// over the measured deciles' range (10 % to 90 %), floored at 0.01 rad. NaN when either has
/// none (a simulator without grain rotations is compared on the rest).
double grainRotationError(const std::vector<double>& measured,
                          const std::vector<double>& simulated);

}  // namespace avatar
