// A load station: every grain's centroid and orientation at one instant, and optionally the
// contacts between them. The same table comes from LS-DEM (a state file, or `stations.csv`
// written by a run) and from imaging (the grain table of `avatar segment`, or a tracking table of
// translations and rotations relative to a reference station), so an analysis cannot tell which
// source it was given.
//
// Files (CSV with a header row; columns by name, extra columns ignored; SI units):
//   station:  id,x_m,y_m,z_m,qw,qx,qy,qz            (quaternion: grain frame -> world)
//   tracking: id,tx_m,ty_m,tz_m,rotx_rad,roty_rad,rotz_rad[,converged]
//             (translation of the centroid and rotation vector axis*angle, world frame, from the
//              reference station; rows with converged = 0 are dropped)
//   contacts: a,b,x_m,y_m,z_m,nx,ny,nz,fx_N,fy_N,fz_N,dx_m,dy_m,dz_m
//             (grain ids; b < 0 for a wall; force and normal act on a; branch d from b's centroid
//              to a's, or from the wall contact point to a's centroid)
// A DEM state file (state_io.h) is read as a station with id = line order of the grains.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace avatar {

struct GrainPose {
  int64_t id = 0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct StationContact {
  int64_t a = 0, b = 0;  ///< grain ids; b < 0: a wall
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, acting on a
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();   ///< on a
  Eigen::Vector3d branch_m = Eigen::Vector3d::Zero();  ///< towards a's centroid
};

struct Station {
  std::vector<GrainPose> grains;         ///< sorted by id, ids unique
  std::vector<StationContact> contacts;  ///< empty when not known
};

/// Reads a station CSV, or a DEM state file when the first data line is not a CSV header.
/// Throws std::runtime_error naming the file (and line or column) for bad input or repeated ids.
Station readStation(const std::string& path);
/// The value of a `# key=value` comment line of a station file (LS-DEM runs record
/// `# axial_strain=...`), or NaN when the file has none.
double stationMetadata(const std::string& path, const std::string& key);
/// The reference station moved by a tracking table (grains missing from the table, or not
/// converged, are left out of the result).
Station applyTracking(const Station& reference, const std::string& trackingPath);
std::vector<StationContact> readContacts(const std::string& path);

/// `metadata`: `# key=value` comment lines written before the header.
void writeStation(const std::string& path, const Station& station,
                  const std::vector<std::pair<std::string, double>>& metadata = {});
void writeContacts(const std::string& path, const std::vector<StationContact>& contacts);
/// The tracking table that turns `reference` into `current` (grains in both).
void writeTracking(const std::string& path, const Station& reference, const Station& current);

/// Sorts by id and throws (naming `source`) when an id repeats.
void sortById(std::vector<GrainPose>& grains, const std::string& source);

}  // namespace avatar
