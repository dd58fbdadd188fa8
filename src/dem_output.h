// What a run writes: a time series (CSV), grains and contacts for ParaView (legacy VTK), and the
// scene as one .vdb on request (scene.h). Every file is written whole (temporary file + rename).
#pragma once

#include "avatar/dem/membrane.h"
#include "avatar/dem/simulation.h"
#include "avatar/vdb/triangle_mesh.h"

#include <map>
#include <string>
#include <vector>

namespace avatar {

/// Rows of time, kinetic energy, contacts and the force on every wall (vector and normal sum),
/// one per record() call;
/// write() rewrites the whole file (atomically), so a crash never leaves a torn CSV.
class TimeSeries {
 public:
  void record(const Simulation& sim);
  void write(const std::string& path) const;
  std::size_t rows() const { return rows_.size(); }

 private:
  std::vector<std::string> wallNames_;
  std::vector<std::string> rows_;
};

/// Grain surfaces as triangle meshes (one mesh per avatar, placed per grain), with cell data per
/// grain: id, velocity (m/s), angular velocity (rad/s) and rotation vector (axis * angle, rad,
/// of the orientation). ParaView opens it directly.
class GrainVtkWriter {
 public:
  void write(const std::string& path, const Simulation& sim);

 private:
  std::map<const Avatar*, TriangleMesh> meshes_;  ///< voxel units, avatar frame
};

/// The membrane's surface (triangles of sphere centres) with each sphere's displacement (m).
void writeMembraneVtk(const std::string& path, const Membrane& membrane, const Simulation& sim);
/// The plane walls (platen faces) as disks of `radius_m`.
void writePlatensVtk(const std::string& path, const Simulation& sim, double radius_m);

/// Contacts as lines from b's centroid to a's (to the contact point for walls), with cell data:
/// force on a (N), normal force (N) and overlap (m).
void writeContactsVtk(const std::string& path, const Simulation& sim);

}  // namespace avatar

#include "avatar/dem/scene.h"
#include "avatar/dem/state_io.h"

namespace avatar {

/// The grains (membrane spheres left out) as placed grains (for scene .vdb export, scene.h).
std::vector<PlacedGrain> placedGrains(const Simulation& sim);
/// The bodies as a state file's grains, avatar ids from `idOf` (periodic cell included).
GrainState grainState(const Simulation& sim, const std::function<std::string(const Avatar*)>& idOf);

}  // namespace avatar
