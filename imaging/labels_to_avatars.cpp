#include "avatar/imaging/labels_to_avatars.h"

#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/level_set_mesh.h"

#include <map>
#include <stdexcept>

namespace avatar {

std::vector<LabelledGrain> avatarsFromLabels(const LabelVolume& volume, AvatarOptions options) {
  if (volume.labels.size() != std::size_t(volume.dims.prod()) || volume.labels.empty())
    throw std::invalid_argument("label volume: the number of labels does not match its dimensions");
  options.material.voxelSize_m = volume.voxelSize_m;
  validate(options.material);
  ensureOpenVdbInitialized();
  std::map<int32_t, openvdb::FloatGrid::Ptr> indicator;  // ordered: output sorted by label
  const int nx = volume.dims.x(), ny = volume.dims.y();
  for (int k = 0; k < volume.dims.z(); ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int32_t label =
            volume.labels[std::size_t(i) +
                          std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k))];
        if (label == 0) continue;
        auto& grid = indicator[label];
        if (!grid) grid = openvdb::FloatGrid::create(0.5f);
        auto acc = grid->getAccessor();
        // Inside voxels at -0.5 and their neighbours at +0.5: the zero crossing is the label edge.
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const openvdb::Coord c(i + dx, j + dy, k + dz);
              if (!acc.isValueOn(c)) acc.setValueOn(c, 0.5f);
            }
        acc.setValueOn(openvdb::Coord(i, j, k), -0.5f);
      }
  if (indicator.empty())
    throw std::invalid_argument("label volume holds no grain (every label is 0)");
  std::vector<LabelledGrain> out;
  for (const auto& [label, grid] : indicator) {
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    const TriangleMesh mesh = zeroLevelSetMesh(*grid);
    FramePose pose;
    LabelledGrain g;
    g.label = label;
    g.grain.avatar = makeMeshAvatar(mesh, options, &pose);
    g.grain.position_m = pose.centroid_vox * volume.voxelSize_m;
    g.grain.orientation = Eigen::Quaterniond(pose.axes);
    out.push_back(g);
  }
  return out;
}

}  // namespace avatar
