#include "avatar/vdb/float_grid.h"

#include <openvdb/tools/SignedFloodFill.h>

#include <mutex>

namespace avatar {

void ensureOpenVdbInitialized() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr toFloatGrid(const SparseSdf& field, const Eigen::Vector3f& originIndex) {
  ensureOpenVdbInitialized();
  auto grid = openvdb::FloatGrid::create(field.clampValue_vox());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto xform = openvdb::math::Transform::createLinearTransform(1.0);
  xform->postTranslate(openvdb::Vec3d(-originIndex.x(), -originIndex.y(), -originIndex.z()));
  grid->setTransform(xform);
  auto acc = grid->getAccessor();
  const Eigen::Vector3i lo = field.loIndex(), dims = field.voxelDims();
  for (int k = lo.z(); k < lo.z() + dims.z(); ++k)
    for (int j = lo.y(); j < lo.y() + dims.y(); ++j)
      for (int i = lo.x(); i < lo.x() + dims.x(); ++i) {
        float v;
        if (field.value(i, j, k, v)) acc.setValueOn(openvdb::Coord(i, j, k), v);
      }
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

DenseSdf denseFromFloatGrid(const openvdb::FloatGrid& grid, int padding_vox) {
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  const Eigen::Vector3i lo(box.min().x() - padding_vox, box.min().y() - padding_vox,
                           box.min().z() - padding_vox);
  const Eigen::Vector3i dims(box.dim().x() + 2 * padding_vox, box.dim().y() + 2 * padding_vox,
                             box.dim().z() + 2 * padding_vox);
  DenseSdf dense(lo, dims, grid.background());
  auto acc = grid.getConstAccessor();
  for (int k = lo.z(); k < lo.z() + dims.z(); ++k)
    for (int j = lo.y(); j < lo.y() + dims.y(); ++j)
      for (int i = lo.x(); i < lo.x() + dims.x(); ++i)
        dense.at(i, j, k) = acc.getValue(openvdb::Coord(i, j, k));
  return dense;
}

openvdb::FloatGrid::Ptr floatGridFromDense(const DenseSdf& dense, float background_vox) {
  ensureOpenVdbInitialized();
  auto grid = openvdb::FloatGrid::create(background_vox);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = grid->getAccessor();
  for (int k = 0; k < dense.dims.z(); ++k)
    for (int j = 0; j < dense.dims.y(); ++j)
      for (int i = 0; i < dense.dims.x(); ++i) {
        const int I = dense.lo.x() + i, J = dense.lo.y() + j, K = dense.lo.z() + k;
        acc.setValueOn(openvdb::Coord(I, J, K), dense.at(I, J, K));
      }
  return grid;
}

}  // namespace avatar
