#include "avatar/dem/scene.h"

#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/vdb_file.h"

#include <openvdb/tools/SignedFloodFill.h>

#include <cmath>
#include <stdexcept>

namespace avatar {

double phiWorld_m(const PlacedGrain& g, const Eigen::Vector3d& world_m) {
  const double voxel = g.avatar->voxelSize_m();
  const Eigen::Vector3d frame = g.orientation.conjugate() * (world_m - g.position_m) / voxel;
  const PhiGrad s = g.avatar->sampleFrame(float(frame.x()), float(frame.y()), float(frame.z()));
  return double(s.phi) * voxel;
}

openvdb::FloatGrid::Ptr sceneToGrid(const std::vector<PlacedGrain>& grains, double sceneVoxel_m) {
  if (!(sceneVoxel_m > 0.0)) throw std::invalid_argument("scene voxel size must be positive (m)");
  ensureOpenVdbInitialized();
  const float background = 3.f;  // scene voxels
  auto grid = openvdb::FloatGrid::create(background);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("scene");
  grid->insertMeta("voxel_size_m", openvdb::DoubleMetadata(sceneVoxel_m));
  grid->insertMeta("grain_count", openvdb::Int64Metadata(int64_t(grains.size())));
  auto acc = grid->getAccessor();
  for (const PlacedGrain& g : grains) {
    if (!g.avatar) throw std::invalid_argument("a placed grain has no avatar");
    const Eigen::Vector3d c = g.position_m / sceneVoxel_m;
    const double r = g.avatar->boundingRadius_m() / sceneVoxel_m + background;
    for (int k = int(std::floor(c.z() - r)); k <= int(std::ceil(c.z() + r)); ++k)
      for (int j = int(std::floor(c.y() - r)); j <= int(std::ceil(c.y() + r)); ++j)
        for (int i = int(std::floor(c.x() - r)); i <= int(std::ceil(c.x() + r)); ++i) {
          const float phi =
              float(phiWorld_m(g, Eigen::Vector3d(i, j, k) * sceneVoxel_m) / sceneVoxel_m);
          if (std::abs(phi) >= background) continue;
          const openvdb::Coord ijk(i, j, k);
          if (!acc.isValueOn(ijk) || phi < acc.getValue(ijk)) acc.setValueOn(ijk, phi);
        }
  }
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

void writeSceneVdb(const std::string& path, const std::vector<PlacedGrain>& grains,
                   double sceneVoxel_m) {
  writeVdbFile(path, openvdb::GridPtrVec{sceneToGrid(grains, sceneVoxel_m)});
}

}  // namespace avatar
