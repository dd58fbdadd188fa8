#include "avatar/imaging/image_contacts.h"

#include "avatar/imaging/neck_fit.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/vdb/atomic_file.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace avatar {

namespace {

struct FrameSampler {
  const PlacedGrain& grain;
  Eigen::Matrix3d toFrame;  ///< world metres -> avatar frame voxels (rotation / voxel size)
  /// One grain accessor for the pair's whole lattice (visited x fastest, so rows and planes
  /// revisit what the last ones decoded): the accessor-less sampleFrame resolves the stencil's
  /// sub-bricks afresh for every sample. The same contacts to the bit; 125 irregular grains of
  /// D = 30, 299 contacts: 7.8 -> 2.6 s (a per-pair patch Accessor: 3.9 s), 0.85 s with the lens
  /// below.
  std::unique_ptr<SparseSdf::GrainAccessor> accessor;  // 160 KB: on the heap
  explicit FrameSampler(const PlacedGrain& g)
      : grain(g),
        toFrame(g.orientation.conjugate().toRotationMatrix() / g.avatar->voxelSize_m()),
        accessor(std::make_unique<SparseSdf::GrainAccessor>(g.avatar->field())) {}
  /// phi (the avatar's voxels) and grad phi (world axes) at a world point.
  PhiGrad at(const Eigen::Vector3d& world_m, Eigen::Vector3d& gradient) const {
    const PhiGrad s = grain.avatar->sampleFrame(*accessor, toFrame * (world_m - grain.position_m));
    gradient = grain.orientation * Eigen::Vector3d(s.grad[0], s.grad[1], s.grad[2]);
    return s;
  }
};

}  // namespace

std::optional<ImageContact> imageContact(const PlacedGrain& first, const PlacedGrain& second,
                                         const ImageContactOptions& options) {
  const double r1 = first.avatar->boundingRadius_m(), r2 = second.avatar->boundingRadius_m();
  const Eigen::Vector3d c1 = first.position_m, c2 = second.position_m;
  if ((c2 - c1).norm() > r1 + r2) return std::nullopt;
  const double v1 = first.avatar->voxelSize_m(), v2 = second.avatar->voxelSize_m();
  // The lattice covers the intersection of the two bounding boxes.
  const Eigen::Vector3d lo = (c1.array() - r1).max(c2.array() - r2);
  const Eigen::Vector3d hi = (c1.array() + r1).min(c2.array() + r2);
  if ((hi - lo).minCoeff() < 0.0) return std::nullopt;
  const double h = options.latticeSpacing_vox * v1;
  const Eigen::Vector3i count = ((hi - lo) / h).array().ceil().cast<int>() + 1;
  const FrameSampler s1(first), s2(second);
  struct Sample {
    Eigen::Vector3d x, dn;
    double f;
  };
  std::vector<Sample> samples;
  double f0 = 1e300;
  // Only the lens where both bounding spheres, widened by the cut, overlap can hold a point with
  // f below the cut (each grain's surface lies inside its bounding sphere): the box's corners
  // are skipped without sampling.
  const double cut = options.weightCutoff + options.touching_vox;  // first grain's voxels
  const double cut_m = cut * v1;
  const double reach1 = (r1 + cut_m) * (r1 + cut_m), reach2 = (r2 + cut_m) * (r2 + cut_m);
  for (int k = 0; k < count.z(); ++k)
    for (int j = 0; j < count.y(); ++j)
      for (int i = 0; i < count.x(); ++i) {
        const Eigen::Vector3d x = lo + h * Eigen::Vector3d(i, j, k);
        if ((x - c1).squaredNorm() > reach1 || (x - c2).squaredNorm() > reach2) continue;
        Eigen::Vector3d g1, g2;
        const PhiGrad p1 = s1.at(x, g1);
        if (p1.outsideBand || double(p1.phi) > cut) continue;
        const PhiGrad p2 = s2.at(x, g2);
        if (p2.outsideBand) continue;
        const double f =
            std::max(double(p1.phi) * v1, double(p2.phi) * v2) / v1;  // first grain's voxels
        if (f > cut) continue;
        samples.push_back({x, g1 - g2, f});
        f0 = std::min(f0, f);
      }
  if (samples.empty() || f0 > options.touching_vox) return std::nullopt;
  double wSum = 0.0;
  Eigen::Vector3d xSum = Eigen::Vector3d::Zero(), nSum = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    if (s.f - f0 > options.weightCutoff) continue;
    const double w = std::exp(-(s.f - f0));
    wSum += w;
    xSum += w * s.x;
    nSum += w * s.dn;
  }
  if (!(nSum.norm() > 0.0)) return std::nullopt;
  ImageContact c;
  c.centroid_m = xSum / wSum;
  c.normal = nSum.normalized();
  c.minProximity_vox = f0;
  return c;
}

std::vector<ImageContact> imageContacts(const std::vector<PlacedGrain>& grains,
                                        const ImageContactOptions& options) {
  std::vector<std::size_t> byX(grains.size());
  for (std::size_t g = 0; g < grains.size(); ++g) byX[g] = g;
  std::sort(byX.begin(), byX.end(), [&](std::size_t a, std::size_t b) {
    return grains[a].position_m.x() < grains[b].position_m.x() ||
           (grains[a].position_m.x() == grains[b].position_m.x() && a < b);
  });
  double rMax = 0.0;
  for (const PlacedGrain& g : grains) rMax = std::max(rMax, g.avatar->boundingRadius_m());
  std::vector<std::vector<ImageContact>> perGrain(grains.size());
  tbb::parallel_for(std::size_t(0), byX.size(), [&](std::size_t s) {
    const std::size_t a = byX[s];
    for (std::size_t t = s + 1; t < byX.size(); ++t) {
      const std::size_t b = byX[t];
      if (grains[b].position_m.x() - grains[a].position_m.x() > 2.0 * rMax) break;
      const std::size_t first = std::min(a, b), second = std::max(a, b);
      if (auto c = imageContact(grains[first], grains[second], options)) {
        c->first = first;
        c->second = second;
        perGrain[a].push_back(*c);
      }
    }
  });
  std::vector<ImageContact> all;
  for (auto& list : perGrain) all.insert(all.end(), list.begin(), list.end());
  std::sort(all.begin(), all.end(), [](const ImageContact& p, const ImageContact& q) {
    return p.first < q.first || (p.first == q.first && p.second < q.second);
  });
  return all;
}

std::vector<ImageContact> imagedContacts(const ImagingResult& result,
                                         const ImageContactOptions& options) {
  std::vector<PlacedGrain> grains;
  std::map<int32_t, std::size_t> indexOf;
  for (std::size_t g = 0; g < result.grains.size(); ++g) {
    grains.push_back(result.grains[g].grain);
    indexOf[result.grains[g].label] = g;
  }
  std::map<std::pair<std::size_t, std::size_t>, ImageContact> byPair;
  for (const ImageContact& c : imageContacts(grains, options)) byPair[{c.first, c.second}] = c;
  const double voxel_m = result.voxelSize_m;
  for (const ContactSplit& split : result.splits) {
    if (!split.neckFitted) continue;
    const auto a = indexOf.find(split.first), b = indexOf.find(split.second);
    if (a == indexOf.end() || b == indexOf.end()) continue;
    const auto approach = closestApproach(split.neckFirst, split.neckSecond, split.neckCentre_vox);
    // Touching as for the level sets: f at the closest approach is half the gap.
    if (!approach || 0.5 * approach->gap_vox > options.touching_vox) continue;
    // The split's normal points from split.first; the contact's from its lower grain index.
    ImageContact c;
    c.first = std::min(a->second, b->second);
    c.second = std::max(a->second, b->second);
    c.centroid_m = approach->point_vox * voxel_m;
    c.normal = a->second < b->second ? approach->normal : Eigen::Vector3d(-approach->normal);
    c.minProximity_vox = 0.5 * approach->gap_vox;
    byPair[{c.first, c.second}] = c;
  }
  std::vector<ImageContact> all;
  for (const auto& [pair, c] : byPair) all.push_back(c);
  return all;
}

void writeImageContacts(const std::string& path, const std::vector<ImageContact>& contacts,
                        const std::vector<int32_t>& ids) {
  writeTextAtomically(path, 9, [&](std::ostream& out) {
    out << "first,second,x_m,y_m,z_m,nx,ny,nz,min_proximity_vox\n";
    for (const ImageContact& c : contacts)
      out << ids[c.first] << "," << ids[c.second] << "," << c.centroid_m.x() << ","
          << c.centroid_m.y() << "," << c.centroid_m.z() << "," << c.normal.x() << ","
          << c.normal.y() << "," << c.normal.z() << "," << c.minProximity_vox << "\n";
  });
}

}  // namespace avatar
