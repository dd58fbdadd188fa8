// Where a level set's inside can be read: bounds on the points at which the stencil sampler
// (stencil_sampler.h) returns phi < 0, for contact culling.
//
// Why bounds of the sampled field and not of the surface nodes: nodes sit on the zero level set
// but the interpolated surface between them reaches beyond the nodes' box by up to ~0.5 voxel at
// the tips of 8-voxel sand-like grains (measured: 223 samples inside another grain from nodes
// beyond its node box + 0.5 voxel in 12,000 steps). A cull must never skip a node that the
// sampler would read inside, or it changes the contacts.
#pragma once

#include "avatar/vdb/sparse_sdf.h"

#include <Eigen/Core>

namespace avatar {

struct InsideExtent {
  Eigen::Vector3f lo = Eigen::Vector3f::Zero();  ///< index coordinates, voxels
  Eigen::Vector3f hi = Eigen::Vector3f::Zero();
  float radius_vox = 0.f;  ///< about the centre given to insideExtentOf
};

/// Every point x at which field.sample(x) reads phi < 0 lies in [lo, hi] and within radius_vox
/// of `centre` (index coordinates). A branch and bound over the half-cells (where the sampler's
/// stencil is fixed) with rigorous lower bounds of the sampler's phi on boxes; the box's faces
/// exceed the sampled inside by up to ~0.1 voxel, the radius by up to ~0.2 (against the extremes
/// of samples 0.1 voxel apart on spheres, ellipsoids, irregular and sand-like grains of 7-17
/// voxels: box 0.01-0.41, mostly under 0.14; radius 0.09-0.20). Milliseconds per
/// grain (a D = 40 sphere, the worst measured: 0.14 s). Why our own: OpenVDB bounds active
/// voxels (evalActiveVoxelBoundingBox), not where an interpolant reads below zero.
/// Throws std::invalid_argument when nothing reads inside.
InsideExtent insideExtentOf(const SparseSdf& field, const Eigen::Vector3f& centre);

/// Edge of the smallest box the bound search refines to, voxels.
constexpr double kInsideExtentResolution_vox = 1.0 / 32.0;

}  // namespace avatar
