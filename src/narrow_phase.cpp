#include "avatar/dem/narrow_phase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace avatar {
namespace {

/// A node of `master` found inside `surface`.
struct NodeHit {
  uint32_t key;
  double overlap_m;
  Eigen::Vector3d point_m;
  Eigen::Vector3d normal;  ///< outward normal of the surface side
  bool deep;
};

/// Keeps the node nearest to touching (largest overlap, negative for a gap) in `nearest`.
void keepNearest(NodeHit* nearest, const NodeHit& h) {
  if (nearest && h.overlap_m > nearest->overlap_m) *nearest = h;
}

/// Nodes of the grain `master` inside `surface` (a grain or a wall), appended in node order.
/// `nearest` (optional) receives the node with the smallest phi, touching or not (the per-pair
/// search starts there: between nodes the surfaces may touch where no node does).
void findNodeHits(const ContactSide& master, const ContactSide& surface, uint32_t sideBit,
                  std::vector<NodeHit>& hits, PairResult& result, NodeHit* nearest) {
  const Avatar& m = *master.avatar;
  const double voxM = m.voxelSize_m();
  const std::size_t count = m.nodeCount();
  if (surface.wall) {
    // Analytic surface: only grains within reach of the wall are worth a node loop.
    Eigen::Vector3d g;
    if (surface.wall->phi_m(master.position_m, g) > m.boundingRadius_m()) return;
    for (std::size_t n = 0; n < count; ++n) {
      const Eigen::Vector3d p = master.position_m + master.rotation * (m.node(n).cast<double>() * voxM);
      ++result.nodeChecks;
      const double phi = surface.wall->phi_m(p, g);
      const NodeHit h{uint32_t(n) | sideBit, -phi, p, g, false};
      if (phi < 0.0) hits.push_back(h);
      keepNearest(nearest, h);
    }
    return;
  }
  const Avatar& s = *surface.avatar;
  const double voxS = s.voxelSize_m();
  // Master frame (voxels of M) -> surface index coordinates (voxels of S), in float: the node
  // loop is the hot path of the whole simulation.
  const Eigen::Matrix3d rot = surface.rotation.transpose() * master.rotation * (voxM / voxS);
  const Eigen::Vector3d shift = surface.rotation.transpose() * (master.position_m - surface.position_m) / voxS;
  const Eigen::Matrix3f r = rot.cast<float>();
  const Eigen::Vector3f t = shift.cast<float>();
  const Eigen::Vector3f origin = s.originIndex();
  const float reach = s.boundingRadius_vox();
  const float reach2 = reach * reach;
  // Cheap rejection of the whole grain: no node of M can be inside S's bounding sphere.
  if (t.norm() > reach + m.boundingRadius_vox() * float(voxM / voxS)) return;
  SparseSdf::Accessor acc(s.field());
  for (std::size_t n = 0; n < count; ++n) {
    const Eigen::Vector3f y = r * m.node(n) + t;
    if (y.squaredNorm() > reach2) continue;
    ++result.nodeChecks;
    const PhiGrad sample = acc.sample(y.x() + origin.x(), y.y() + origin.y(), y.z() + origin.z());
    const bool inside = sample.phi < 0.f;
    if (!inside && (!nearest || sample.outsideBand || -double(sample.phi) * voxS <= nearest->overlap_m)) continue;
    Eigen::Vector3d g(sample.grad[0], sample.grad[1], sample.grad[2]);
    const double gn = g.norm();
    g = gn > 0.0 ? Eigen::Vector3d(g / gn) : Eigen::Vector3d(y.cast<double>().normalized());
    const NodeHit h{uint32_t(n) | sideBit, -double(sample.phi) * voxS,
                    surface.position_m + surface.rotation * (y.cast<double>() * voxS), surface.rotation * g,
                    sample.outsideBand};
    if (inside) hits.push_back(h);
    keepNearest(nearest, h);
  }
}

/// The deepest point of `master`'s surface inside `surface`, searched from a node by projected
/// gradient steps along master's surface (backtracking), each re-projected onto phi_master = 0.
/// Why: between nodes the true deepest point can be deeper by O(spacing^2 / R); the pair laws
/// need the true overlap.
NodeHit refineDeepest(const ContactSide& master, const ContactSide& surface, NodeHit hit) {
  SparseSdf::Accessor accM(master.avatar->field());
  std::unique_ptr<SparseSdf::Accessor> accS;
  if (surface.avatar) accS = std::make_unique<SparseSdf::Accessor>(surface.avatar->field());
  double step = 0.5 * master.avatar->voxelSize_m();
  Eigen::Vector3d p = hit.point_m;
  SideSample sS = sampleSide(surface, accS.get(), p);
  // Lateral accuracy of 1/20 voxel is plenty: the depth error is offset^2 / (2 R*), under 1e-3
  // voxel for radii above a voxel.
  const double finest = 0.05 * master.avatar->voxelSize_m();
  for (int it = 0; it < 24 && step > finest; ++it) {
    const SideSample sM = sampleSide(master, &accM, p);
    Eigen::Vector3d tangent = sS.normal - sS.normal.dot(sM.normal) * sM.normal;
    const double size = tangent.norm();
    if (size < 1e-4) break;
    Eigen::Vector3d trial = p - step * tangent / size;
    for (int k = 0; k < 2; ++k) {
      const SideSample onM = sampleSide(master, &accM, trial);
      trial -= onM.phi_m * onM.normal;
    }
    const SideSample sTrial = sampleSide(surface, accS.get(), trial);
    if (-sTrial.phi_m > hit.overlap_m && !sTrial.outsideBand) {
      p = trial;
      sS = sTrial;
      hit.overlap_m = -sTrial.phi_m;
      step *= 1.5;
    } else {
      step *= 0.5;
    }
  }
  hit.point_m = p;
  hit.normal = sS.normal;
  return hit;
}

}  // namespace

void collide(const ContactSide& a, const ContactSide& b, const ContactModel& model, const NarrowPhaseOptions& options,
             double dt_s, std::vector<ContactRecord>& records, PairResult& result) {
  thread_local std::vector<NodeHit> hits;
  thread_local std::vector<ContactRecord> next;
  hits.clear();
  const bool perPair = options.mode == ContactMode::PerPair;
  // Per pair: the nearest node on each side, touching or within a voxel of touching.
  NodeHit nearA{0, -std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), false};
  NodeHit nearB = nearA;
  findNodeHits(a, b, 0u, hits, result, perPair ? &nearA : nullptr);
  const std::size_t fromA = hits.size();
  if (!b.wall) findNodeHits(b, a, ContactRecord::kSideBit, hits, result, perPair ? &nearB : nullptr);
  if (perPair) {
    hits.clear();
    const bool onA = nearA.overlap_m >= nearB.overlap_m;
    NodeHit best = onA ? nearA : nearB;
    const double voxel = (onA ? a : b).avatar->voxelSize_m();
    if (std::isfinite(best.overlap_m) && best.overlap_m > -voxel) {
      if (options.refineDeepestPoint) best = onA ? refineDeepest(a, b, best) : refineDeepest(b, a, best);
      if (best.overlap_m > 0.0) {
        best.key = 0;
        best.normal = onA ? best.normal : Eigen::Vector3d(-best.normal);  // push A away from B
        hits.push_back(best);
      }
    }
  } else {
    for (std::size_t h = fromA; h < hits.size(); ++h) hits[h].normal = -hits[h].normal;
  }

  next.clear();
  const double mEff = effectiveMass_kg(a, b);
  const Eigen::Vector3d relativeSpin = a.angularVelocity_rad_s - b.angularVelocity_rad_s;
  std::unique_ptr<SparseSdf::Accessor> accA, accB;
  if (model.needsCurvature()) {
    accA = std::make_unique<SparseSdf::Accessor>(a.avatar->field());
    if (b.avatar) accB = std::make_unique<SparseSdf::Accessor>(b.avatar->field());
  }
  auto previous = records.begin();
  for (const NodeHit& h : hits) {
    ContactRecord rec;
    rec.key = h.key;
    while (previous != records.end() && previous->key < h.key) ++previous;
    if (previous != records.end() && previous->key == h.key) rec.history = previous->history;
    ContactGeometry g;
    g.point_m = h.point_m;
    g.normal = h.normal;
    g.overlap_m = h.overlap_m;
    g.relativeVelocity_m_s = a.pointVelocity_m_s(h.point_m) - b.pointVelocity_m_s(h.point_m);
    g.relativeAngularVelocity_rad_s = relativeSpin;
    g.effectiveMass_kg = mEff;
    if (accA) {
      g.radiusA_m = curvatureRadius_m(a, *accA, h.point_m);
      g.radiusB_m = b.avatar ? curvatureRadius_m(b, *accB, h.point_m) : curvatureRadius_m(b, *accA, h.point_m);
    }
    const ContactForce f = model.evaluate(g, dt_s, rec.history);
    rec.point_m = h.point_m;
    rec.normal = h.normal;
    rec.force_N = f.force_N;
    rec.overlap_m = h.overlap_m;
    result.forceA_N += f.force_N;
    result.torqueA_Nm += (h.point_m - a.position_m).cross(f.force_N) + f.momentA_Nm;
    result.torqueB_Nm -= (h.point_m - b.position_m).cross(f.force_N) + f.momentA_Nm;
    result.stiffness_N_m += f.stiffness_N_m;
    result.deepNodes += h.deep ? 1u : 0u;
    next.push_back(rec);
  }
  // Node keys are already ascending (A's nodes, then B's with the side bit).
  records.swap(next);
}

}  // namespace avatar
