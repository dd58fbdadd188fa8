#pragma once
// One run of an avatar's surface nodes (Avatar::clusterNodes: kClusterSize nodes, fixed point,
// x then y then z) carried into another grain's frame and culled against where that grain can
// read inside, all at once: the contact's hot path (most of a per-node step on sand-shaped
// grains was this transform and its branches, one node at a time).
#include <Eigen/Core>

#include <cstdint>

namespace avatar {

/// Where a cluster's nodes go and which of them to keep.
struct ClusterCull {
  Eigen::Matrix3f rotation;  ///< node frame (voxels of the node's grain) -> the other's frame
  Eigen::Vector3f shift;     ///< added after the rotation (voxels of the other grain)
  float reach;               ///< radius about the other's origin: farther is culled
  Eigen::Vector3f boxLo;     ///< the other's box: beyond it on any axis is culled
  Eigen::Vector3f boxHi;
};

/// Transforms the first `count` (<= 16) nodes of `nodes` (Avatar::clusterNodes) into x, y, z
/// (16 floats each) and returns a bit per node (bit i: node i is within both the sphere and the
/// box). Bit for bit what one node at a time computes (rotation * node + shift and the cull's
/// comparisons: the same float operations in the same order), four lanes at a time where SSE2 is
/// available. The run must hold all kClusterSize slots (Avatar pads its last run).
uint32_t transformCluster(const int16_t* nodes, unsigned count, const ClusterCull& cull, float* x,
                          float* y, float* z);

/// The same, one node at a time (the reference the batched one is tested against, and the build
/// without SSE2).
uint32_t transformClusterScalar(const int16_t* nodes, unsigned count, const ClusterCull& cull,
                                float* x, float* y, float* z);

/// For each of `count` runs (Avatar::nodeClusters: centre xyz, radius w, node frame), how far its
/// bounding sphere, carried over and scaled by `scale` (the voxel sizes' ratio), lies beyond the
/// sphere and the box: max(|c| - reach, distance from c to the box) - scale w, into far[0, count).
/// Positive: none of its nodes is within either. Bit for bit the scalar's, four runs at a time.
void clusterDistances(const Eigen::Vector4f* clusters, std::size_t count, const ClusterCull& cull,
                      float scale, float* far);
void clusterDistancesScalar(const Eigen::Vector4f* clusters, std::size_t count,
                            const ClusterCull& cull, float scale, float* far);

}  // namespace avatar
