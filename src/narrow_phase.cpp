#include "avatar/dem/narrow_phase.h"

#include "avatar/dem/cluster_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

/// Per pair, how far apart (voxels of the surface side) a node may be for the deepest-point
/// search to start from it: at least half a voxel, and the master's node gap (between nodes the
/// surfaces come closer than at any node), but within the stored band (screening reads it).
float searchGap_vox(const Avatar& master) { return std::clamp(master.nodeGap_vox(), 0.5f, 0.9f); }
/// phi at a point and at its nearest voxel differ by at most half a voxel diagonal.
constexpr float kHalfDiagonal_vox = 0.8660254f;

/// Keeps the node nearest to touching (largest overlap, negative for a gap) in `nearest`.
void keepNearest(NodeHit* nearest, const NodeHit& h) {
  if (nearest && h.overlap_m > nearest->overlap_m) *nearest = h;
}

double sphereRadius_m(const Avatar& a) { return double(a.sphereRadius_vox()) * a.voxelSize_m(); }

/// phi (m, positive outside) and its unit gradient of a side known in closed form: a wall, or a
/// sphere avatar (its centre is the side's position).
double analyticPhi_m(const ContactSide& side, const Eigen::Vector3d& p_m,
                     Eigen::Vector3d& gradient) {
  if (side.wall) return side.wall->phi_m(p_m, gradient);
  const Eigen::Vector3d d = p_m - side.position_m;
  const double distance = d.norm();
  gradient = distance > 0.0 ? Eigen::Vector3d(d / distance) : Eigen::Vector3d::UnitZ();
  return distance - sphereRadius_m(*side.avatar);
}

/// sampleSide, or the closed form where `analytic` (a sphere side).
SideSample sampleSurface(const ContactSide& side, SparseSdf::Accessor* accessor,
                         const Eigen::Vector3d& p_m, bool analytic) {
  if (!analytic) return sampleSide(side, accessor, p_m);
  SideSample out;
  out.phi_m = analyticPhi_m(side, p_m, out.normal);
  return out;
}

/// Nodes of the grain `master` inside `surface` (a grain or a wall), appended in node order.
/// `nearest` (per pair only) receives the node with the smallest phi within kSearchGap_vox of
/// touching (the deepest-point search starts there: between nodes the surfaces may touch where
/// no node does).
/// `clearance_m` receives a lower bound of phi over all of master's nodes (capped by the margins
/// of the culling sphere).
/// `analyticSurface`: the surface is a sphere taken in closed form (walls always are).
void findNodeHits(const ContactSide& master, const ContactSide& surface, uint32_t sideBit,
                  std::vector<NodeHit>& hits, PairResult& result, NodeHit* nearest,
                  double& clearance_m, bool analyticSurface = false) {
  const Avatar& m = *master.avatar;
  const double voxM = m.voxelSize_m();
  const std::size_t count = m.nodeCount();
  if (surface.wall || analyticSurface) {
    // Analytic surface: only grains within reach of it are worth a node loop.
    Eigen::Vector3d g;
    const double centre = analyticPhi_m(surface, master.position_m, g);
    if (centre > m.boundingRadius_m()) {
      clearance_m = std::min(clearance_m, centre - m.boundingRadius_m());
      return;
    }
    for (std::size_t n = 0; n < count; ++n) {
      const Eigen::Vector3d p =
          master.position_m + master.rotation * (m.node(n).cast<double>() * voxM);
      ++result.nodeChecks;
      const double phi = analyticPhi_m(surface, p, g);
      clearance_m = std::min(clearance_m, phi);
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
  const Eigen::Vector3d shift =
      surface.rotation.transpose() * (master.position_m - surface.position_m) / voxS;
  const Eigen::Matrix3f r = rot.cast<float>();
  const Eigen::Vector3f t = shift.cast<float>();
  const Eigen::Vector3f origin = s.originIndex();
  // Which nodes are worth a sample: within the gap (per pair, the search gap) of where S's field
  // can read inside (a sphere about its origin and a box in its frame, Avatar::insideReach_vox),
  // and whose nearest voxel is near or inside S's surface (one cached lookup instead of a
  // 20-value stencil). A culled node is at least `gap` from S's inside.
  const float gap = nearest ? searchGap_vox(m) : 0.f;
  const float reach = s.insideReach_vox() + gap;
  const Eigen::Vector3f boxLo = s.insideBoxLo_vox() - Eigen::Vector3f::Constant(gap);
  const Eigen::Vector3f boxHi = s.insideBoxHi_vox() + Eigen::Vector3f::Constant(gap);
  const ClusterCull cull{r, t, reach, boxLo, boxHi};
  const float screen = gap + kHalfDiagonal_vox;
  float lowest = gap;
  const float scale = float(voxM / voxS);
  // Cheap rejection of the whole grain, as one run about M's origin spanning all its nodes: no
  // node of M can be within either.
  const Eigen::Vector4f wholeGrain(0.f, 0.f, 0.f, m.nodeExtent_vox());
  float apart;
  clusterDistancesScalar(&wholeGrain, 1, cull, scale, &apart);
  if (apart > 0.f) {
    clearance_m = std::min(clearance_m, double(apart + lowest) * voxS);
    return;
  }
  SparseSdf::Accessor acc(s.field());
  const std::vector<Eigen::Vector4f>& clusters = m.nodeClusters();
  // A whole run of nodes beyond the sphere or the box is skipped on its bounding sphere (the
  // runs' distances a chunk at a time, on the stack).
  constexpr std::size_t kChunk = 64;
  float farOf[kChunk];
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (c % kChunk == 0)
      clusterDistances(clusters.data() + c, std::min(kChunk, clusters.size() - c), cull, scale,
                       farOf);
    const float far = farOf[c % kChunk];
    if (far > 0.f) {
      lowest = std::min(lowest, far + gap);
      continue;
    }
    const std::size_t first = c * Avatar::kClusterSize;
    float xs[Avatar::kClusterSize], ys[Avatar::kClusterSize], zs[Avatar::kClusterSize];
    for (uint32_t keep = transformCluster(m.clusterNodes(c),
                                          unsigned(std::min(count - first, Avatar::kClusterSize)),
                                          cull, xs, ys, zs);
         keep != 0; keep &= keep - 1) {
      const unsigned i = unsigned(__builtin_ctz(keep));
      const std::size_t n = first + i;
      const Eigen::Vector3f y(xs[i], ys[i], zs[i]);
      const float px = y.x() + origin.x(), py = y.y() + origin.y(), pz = y.z() + origin.z();
      const float near = acc.nearestValue(px, py, pz);
      if (near > screen) {
        lowest = std::min(lowest, near - kHalfDiagonal_vox);
        continue;
      }
      ++result.nodeChecks;
      const PhiGrad sample = acc.sample(px, py, pz);
      lowest = std::min(
          lowest, sample.outsideBand ? std::min(sample.phi, near - kHalfDiagonal_vox) : sample.phi);
      const bool inside = sample.phi < 0.f;
      if (!inside && (!nearest || sample.outsideBand || sample.phi > gap ||
                      -double(sample.phi) * voxS <= nearest->overlap_m))
        continue;
      Eigen::Vector3d g(sample.grad[0], sample.grad[1], sample.grad[2]);
      const double gn = g.norm();
      g = gn > 0.0 ? Eigen::Vector3d(g / gn) : Eigen::Vector3d(y.cast<double>().normalized());
      const NodeHit h{uint32_t(n) | sideBit, -double(sample.phi) * voxS,
                      surface.position_m + surface.rotation * (y.cast<double>() * voxS),
                      surface.rotation * g, sample.outsideBand};
      if (inside) hits.push_back(h);
      keepNearest(nearest, h);
    }
  }
  clearance_m = std::min(clearance_m, double(lowest) * voxS);
}

/// The deepest point of `master`'s surface inside `surface`, searched from `start` (a point on or
/// near master's surface) by projected gradient steps along master's surface (backtracking), each
/// re-projected onto phi_master = 0. Why: between nodes the true deepest point can be deeper by
/// O(spacing^2 / R); the pair laws need the true overlap. `step_m`: the first step.
/// `analyticSurface`: the surface is a sphere taken in closed form.
NodeHit refineDeepest(const ContactSide& master, const ContactSide& surface,
                      const Eigen::Vector3d& start, double step_m, bool analyticSurface) {
  SparseSdf::Accessor accM(master.avatar->field());
  // On the stack: this runs for every tracked contact every step.
  std::optional<SparseSdf::Accessor> accS;
  if (surface.avatar && !analyticSurface) accS.emplace(surface.avatar->field());
  SparseSdf::Accessor* const surfaceAcc = accS ? &*accS : nullptr;
  // One Newton step onto phi_master = 0 from a point within a fraction of a voxel of it (a node,
  // last step's point, or a tangent step away), keeping the normal there for the next tangent.
  Eigen::Vector3d normalM;
  auto onMaster = [&](const Eigen::Vector3d& p) {
    const SideSample onM = sampleSide(master, &accM, p);
    normalM = onM.normal;
    return Eigen::Vector3d(p - onM.phi_m * onM.normal);
  };
  NodeHit hit{0, 0.0, onMaster(start), Eigen::Vector3d::UnitZ(), false};
  SideSample sS = sampleSurface(surface, surfaceAcc, hit.point_m, analyticSurface);
  hit.overlap_m = -sS.phi_m;
  Eigen::Vector3d normalAtHit = normalM;
  // Lateral accuracy of 1/200 voxel. The depth would need only 1/20 (its error is
  // offset^2 / (2 R*)), but the contact point sets the normal force's moment: a tracked search
  // that stops 1/20 voxel short holds the point behind a rolling grain (measured: 0.03-0.04
  // voxel on average), and that moment drives the roll. A 12-voxel level-set sphere rolling on
  // a plane gained 24 % of its kinetic energy in 17 radii (without friction, its spin alone 29 %;
  // under ten times the load, 420 %); at 1/200 voxel, and tracked steps starting at a quarter
  // voxel (below), 6 %, 4 % and 23 % (the test "a level-set sphere rolling on a plane"). Only
  // checking every node at every step (4.3 x the step time) takes out the rest (1 %): the
  // search keeps to the local depth maximum it started in. Cost: 1.41 x the step time of a
  // static 1,000-grain irregular packing, 1.46 x the README's main job.
  const double finest = 0.005 * master.avatar->voxelSize_m();
  double step = step_m;
  for (int it = 0; it < 24 && step > finest; ++it) {
    const Eigen::Vector3d tangent = sS.normal - sS.normal.dot(normalAtHit) * normalAtHit;
    const double size = tangent.norm();
    if (size < 1e-4) break;
    const Eigen::Vector3d trial = onMaster(hit.point_m - step * tangent / size);
    const SideSample sTrial = sampleSurface(surface, surfaceAcc, trial, analyticSurface);
    if (-sTrial.phi_m > hit.overlap_m && !sTrial.outsideBand) {
      hit.point_m = trial;
      normalAtHit = normalM;
      sS = sTrial;
      hit.overlap_m = -sTrial.phi_m;
      step *= 1.5;
    } else {
      step *= 0.5;
    }
  }
  hit.normal = sS.normal;
  hit.deep = sS.outsideBand;
  return hit;
}

/// A sphere A against a sphere or a wall B in closed form: overlap, normal (pushes A away from B)
/// and the point midway through the overlap, appended to `hits` when they touch. Returns the gap
/// between the surfaces (m; negative when they overlap).
double sphereContact(const ContactSide& a, const ContactSide& b, std::vector<NodeHit>& hits) {
  // From A's centre to B's surface, along `normal` (B's phi and gradient at A's centre).
  Eigen::Vector3d normal;
  const double centreToSurface_m = analyticPhi_m(b, a.position_m, normal);
  const double radiusA = sphereRadius_m(*a.avatar);
  const double overlap = radiusA - centreToSurface_m;
  if (overlap > 0.0)
    hits.push_back({0u, overlap, a.position_m - (radiusA - 0.5 * overlap) * normal, normal, false});
  return -overlap;
}

}  // namespace

void collide(const ContactSide& a, const ContactSide& b, const ContactModel& model,
             const NarrowPhaseOptions& options, double dt_s, std::vector<ContactRecord>& records,
             PairResult& result) {
  thread_local std::vector<NodeHit> hits;
  thread_local std::vector<ContactRecord> next;
  hits.clear();
  const bool perPair = options.mode == ContactMode::PerPair;
  // Spheres in closed form (per pair): a sphere against a sphere or a wall entirely; a sphere
  // against another grain as the surface the grain's nodes and deepest point are searched
  // against, the sphere's own nodes unchecked (the grain's deepest point in the sphere is the
  // pair's overlap).
  const bool sphereA = perPair && options.analyticSpheres && a.avatar->isSphere();
  const bool sphereB = perPair && options.analyticSpheres && b.avatar && b.avatar->isSphere();
  const bool closedForm = sphereA && (b.wall || sphereB);
  // Per pair: the nearest node on each side, touching or within a voxel of touching.
  NodeHit nearA{0, -std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero(),
                Eigen::Vector3d::UnitZ(), false};
  NodeHit nearB = nearA;
  // Per pair, a contact that existed last step is tracked from its point (the search follows it
  // as the grains move) instead of re-checking every node: contact tracking. The nodes are
  // checked again once the pair separates. A second, deeper contact region of two concave grains
  // is not looked for while one is tracked.
  const bool tracked = !closedForm && perPair && options.refineDeepestPoint && records.size() == 1;
  std::size_t fromA = 0;
  double clearance = std::numeric_limits<double>::infinity();
  if (closedForm) {
    clearance = sphereContact(a, b, hits);
  } else if (!tracked) {
    if (!sphereA)
      findNodeHits(a, b, 0u, hits, result, perPair ? &nearA : nullptr, clearance, sphereB);
    fromA = hits.size();
    if (!b.wall && !sphereB)
      findNodeHits(b, a, ContactRecord::kSideBit, hits, result, perPair ? &nearB : nullptr,
                   clearance, sphereA);
  }
  // Per pair the surfaces may be closer between nodes than at any node by the node gap.
  if (perPair && !closedForm)
    clearance -= std::max(a.avatar->nodeGap_vox() * a.avatar->voxelSize_m(),
                          b.avatar ? b.avatar->nodeGap_vox() * b.avatar->voxelSize_m() : 0.0);
  if (perPair && !closedForm) {
    hits.clear();
    // Start from the nearest node, or from last step's contact point (on the same master side)
    // when tracking: the search then needs a step or two.
    bool onA = nearA.overlap_m >= nearB.overlap_m;
    const NodeHit node = onA ? nearA : nearB;
    Eigen::Vector3d start = node.point_m;
    double overlap = node.overlap_m;
    double step = 0.5 * (onA ? a : b).avatar->voxelSize_m();
    if (tracked) {
      onA = (records[0].key & ContactRecord::kSideBit) == 0;
      start = records[0].point_m;
      // A quarter voxel: a first trial step that clears the kinks of the trilinear surface
      // near last step's point, so the search does not stay on the one it held.
      step = 0.25 * (onA ? a : b).avatar->voxelSize_m();
    }
    if (std::isfinite(overlap) || tracked) {
      NodeHit best = node;
      if (options.refineDeepestPoint)
        best = onA ? refineDeepest(a, b, start, step, sphereB)
                   : refineDeepest(b, a, start, step, sphereA);
      if (best.overlap_m > 0.0) {
        best.key = onA ? 0u : ContactRecord::kSideBit;  // which side's surface holds the point
        best.normal = onA ? best.normal : Eigen::Vector3d(-best.normal);  // push A away from B
        hits.push_back(best);
      } else if (options.refineDeepestPoint) {
        clearance = std::min(clearance, -best.overlap_m);  // the searched gap
      }
    }
  } else if (!perPair) {
    for (std::size_t h = fromA; h < hits.size(); ++h) hits[h].normal = -hits[h].normal;
  }

  next.clear();
  const double mEff = effectiveMass_kg(a, b);
  const Eigen::Vector3d relativeSpin = a.angularVelocity_rad_s - b.angularVelocity_rad_s;
  std::optional<SparseSdf::Accessor> accA, accB;
  if (model.needsCurvature() && !hits.empty()) {
    if (!sphereA) accA.emplace(a.avatar->field());
    if (b.avatar && !sphereB) accB.emplace(b.avatar->field());
  }
  auto previous = records.begin();
  for (const NodeHit& h : hits) {
    ContactRecord rec;
    rec.key = h.key;
    if (perPair) {
      if (!records.empty()) rec.history = records.front().history;  // one contact per pair
    } else {
      while (previous != records.end() && previous->key < h.key) ++previous;
      if (previous != records.end() && previous->key == h.key) rec.history = previous->history;
    }
    ContactGeometry g;
    g.point_m = h.point_m;
    g.normal = h.normal;
    g.overlap_m = h.overlap_m;
    g.relativeVelocity_m_s = a.pointVelocity_m_s(h.point_m) - b.pointVelocity_m_s(h.point_m);
    g.relativeAngularVelocity_rad_s = relativeSpin;
    g.effectiveMass_kg = mEff;
    if (model.needsCurvature()) {
      // A sphere's own radius where it is taken in closed form, else the level set's curvature.
      g.radiusA_m = sphereA ? sphereRadius_m(*a.avatar) : curvatureRadius_m(a, *accA, h.point_m);
      g.radiusB_m = b.wall    ? wallCurvatureRadius_m(*b.wall)
                    : sphereB ? sphereRadius_m(*b.avatar)
                              : curvatureRadius_m(b, *accB, h.point_m);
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
    result.normalForce_N += f.normalForce_N;
    result.deepNodes += h.deep ? 1u : 0u;
    next.push_back(rec);
  }
  // Node keys are already ascending (A's nodes, then B's with the side bit).
  records.swap(next);
  result.clearance_m =
      records.empty() && !tracked && std::isfinite(clearance) ? std::max(0.0, clearance) : 0.0;
}

}  // namespace avatar
