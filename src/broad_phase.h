// Broad phase: candidate pairs of grains whose bounding spheres come within a skin distance, from
// a uniform cell grid (periodic where the cell is), kept as a Verlet list and rebuilt only when
// some grain has moved more than half the skin since the last build.
#pragma once

#include "avatar/dem/body.h"
#include "avatar/dem/periodic_cell.h"

#include <array>
#include <cstdint>
#include <vector>

namespace avatar {

struct CandidatePair {
  uint32_t a = 0, b = 0;                    ///< a < b
  std::array<int8_t, 3> image = {0, 0, 0};  ///< B is taken at position_b + image * cell size
  bool operator<(const CandidatePair& o) const { return a != o.a ? a < o.a : b < o.b; }
};

class BroadPhase {
 public:
  /// skin_m: extra distance beyond touching bounding spheres.
  explicit BroadPhase(double skin_m = 0.0) : skin_m_(skin_m) {}
  double skin_m() const { return skin_m_; }
  void setSkin(double skin_m) { skin_m_ = skin_m; }
  /// True before the first build and when a grain (or the periodic cell) moved more than skin / 2.
  bool needsRebuild(const std::vector<Body>& bodies, const PeriodicCell& cell) const;
  /// Candidate pairs sorted by (a, b); remembers positions for needsRebuild(). In a periodic cell
  /// the positions must already be wrapped into it.
  std::vector<CandidatePair> build(const std::vector<Body>& bodies, const PeriodicCell& cell);
  std::size_t builds() const { return builds_; }

  /// For checkpoints: the positions and cell size of the last build.
  const std::vector<Eigen::Vector3d>& referencePositions() const { return reference_; }
  const Eigen::Vector3d& referenceCellSize() const { return referenceCell_; }
  void restore(std::vector<Eigen::Vector3d> positions, const Eigen::Vector3d& cellSize,
               std::size_t builds) {
    reference_ = std::move(positions);
    referenceCell_ = cellSize;
    builds_ = builds;
  }

 private:
  double skin_m_;
  std::vector<Eigen::Vector3d> reference_;
  Eigen::Vector3d referenceCell_ = Eigen::Vector3d::Zero();
  std::size_t builds_ = 0;
};

}  // namespace avatar
