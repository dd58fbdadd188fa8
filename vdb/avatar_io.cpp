#include "avatar/vdb/avatar_io.h"

#include "avatar/vdb/atomic_file.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/vdb_file.h"


#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace avatar {

namespace {

constexpr const char* kBytesType = "avatar_bytes";

void putBytes(openvdb::GridBase& grid, const std::string& name, const std::vector<uint8_t>& bytes) {
  openvdb::UnknownMetadata meta(kBytesType);
  meta.setValue(bytes);
  grid.insertMeta(name, meta);
}

/// Binary metadata of an unregistered type reads back as UnknownMetadata.
bool getBytes(const openvdb::GridBase& grid, const std::string& name, std::vector<uint8_t>& out) {
  const auto meta = grid[name];
  if (!meta) return false;
  const auto* unknown = dynamic_cast<const openvdb::UnknownMetadata*>(meta.get());
  if (!unknown) return false;
  out = unknown->value();
  return true;
}

template <class T>
T requireMeta(const openvdb::GridBase& grid, const std::string& name) {
  const auto meta = grid.getMetadata<openvdb::TypedMetadata<T>>(name);
  if (!meta) throw std::runtime_error("metadata field '" + name + "' is missing or has the wrong type");
  return meta->value();
}

std::vector<uint8_t> nodesToBytes(const Avatar& a) {
  std::vector<uint8_t> out;
  for (std::size_t n = 0; n < a.nodeCount(); ++n) {
    const Eigen::Vector3f p = a.node(n);
    for (int c = 0; c < 3; ++c) {
      const int16_t q = int16_t(std::lround(p[c] / Avatar::kNodeStep_vox));
      uint8_t b[2];
      std::memcpy(b, &q, 2);
      out.insert(out.end(), b, b + 2);
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> nodesFromBytes(const std::vector<uint8_t>& bytes, std::size_t count) {
  if (bytes.size() != count * 6)
    throw std::runtime_error("metadata 'avatar_nodes' holds " + std::to_string(bytes.size()) +
                             " bytes, but node_count says " + std::to_string(count) + " nodes (" +
                             std::to_string(count * 6) + " bytes)");
  std::vector<Eigen::Vector3f> nodes(count);
  for (std::size_t n = 0; n < count; ++n)
    for (int c = 0; c < 3; ++c) {
      int16_t q;
      std::memcpy(&q, bytes.data() + 6 * n + 2 * std::size_t(c), 2);
      nodes[n][c] = float(q) * Avatar::kNodeStep_vox;
    }
  return nodes;
}

}  // namespace

openvdb::FloatGrid::Ptr avatarToGrid(const Avatar& avatar, const std::string& name) {
  auto grid = toFloatGrid(avatar.field(), avatar.originIndex());
  grid->setName(name);
  grid->insertMeta("avatar_format_version", openvdb::Int32Metadata(kAvatarFormatVersion));
  grid->insertMeta("voxel_size_m", openvdb::DoubleMetadata(avatar.voxelSize_m()));
  grid->insertMeta("density_kg_m3", openvdb::DoubleMetadata(avatar.material().density_kg_m3));
  grid->insertMeta("node_count", openvdb::Int64Metadata(int64_t(avatar.nodeCount())));
  grid->insertMeta("volume_vox3", openvdb::DoubleMetadata(avatar.volume_vox3()));
  const Eigen::Vector3d pm = avatar.massProperties().principalMoments_vox5;
  grid->insertMeta("principal_moments_vox5", openvdb::Vec3DMetadata(openvdb::Vec3d(pm.x(), pm.y(), pm.z())));
  grid->insertMeta("bounding_radius_vox", openvdb::FloatMetadata(avatar.boundingRadius_vox()));
  grid->insertMeta("origin_index_vox", openvdb::Vec3SMetadata(openvdb::Vec3s(
      avatar.originIndex().x(), avatar.originIndex().y(), avatar.originIndex().z())));
  // Optional (absent: not a sphere), so files from before it read as they did.
  if (avatar.isSphere())
    grid->insertMeta("sphere_radius_vox", openvdb::FloatMetadata(avatar.sphereRadius_vox()));
  putBytes(*grid, "avatar_nodes", nodesToBytes(avatar));
  putBytes(*grid, "avatar_sparse_sdf", avatar.field().toBytes());
  return grid;
}

AvatarPtr avatarFromGrid(const openvdb::FloatGrid& grid, const AvatarMaterial* material) {
  if (grid.getGridClass() != openvdb::GRID_LEVEL_SET)
    throw std::runtime_error("grid '" + grid.getName() + "' is not a signed-distance (level set) grid");
  std::vector<uint8_t> fieldBytes, nodeBytes;
  if (getBytes(grid, "avatar_sparse_sdf", fieldBytes)) {
    const int version = requireMeta<int32_t>(grid, "avatar_format_version");
    if (version != kAvatarFormatVersion)
      throw std::runtime_error("avatar_format_version " + std::to_string(version) +
                               " is not supported (this build reads version " +
                               std::to_string(kAvatarFormatVersion) + ")");
    AvatarMaterial m;
    m.voxelSize_m = requireMeta<double>(grid, "voxel_size_m");
    m.density_kg_m3 = requireMeta<double>(grid, "density_kg_m3");
    if (material) m = *material;
    const int64_t count = requireMeta<int64_t>(grid, "node_count");
    if (count < 0) throw std::runtime_error("metadata 'node_count' is negative");
    if (!getBytes(grid, "avatar_nodes", nodeBytes))
      throw std::runtime_error("metadata field 'avatar_nodes' is missing");
    const openvdb::Vec3s o = requireMeta<openvdb::Vec3s>(grid, "origin_index_vox");
    const auto sphere = grid.getMetadata<openvdb::FloatMetadata>("sphere_radius_vox");
    return std::make_shared<const Avatar>(
        SparseSdf::fromBytes(fieldBytes), Eigen::Vector3f(o.x(), o.y(), o.z()),
        nodesFromBytes(nodeBytes, std::size_t(count)), m, sphere ? sphere->value() : 0.f);
  }
  // A level set from another tool: values are in its world units.
  if (!material)
    throw std::runtime_error("grid '" + grid.getName() +
                             "' has no avatar metadata; give the voxel size (m) and density to import it");
  const double voxel = grid.voxelSize()[0];
  DenseSdf dense = denseFromFloatGrid(grid, 2);
  for (float& v : dense.values) v = float(v / voxel);
  AvatarOptions options;
  options.material = *material;
  return makeDenseSdfAvatar(dense, options);
}

void writeAvatarVdb(const std::string& path, const Avatar& avatar) {
  writeVdbFile(path, openvdb::GridPtrVec{avatarToGrid(avatar)});
}

AvatarPtr readAvatarVdb(const std::string& path, const AvatarMaterial* material) {
  const openvdb::GridPtrVecPtr grids = readVdbFile(path);
  for (const auto& g : *grids) {
    const auto fg = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
    if (!fg) continue;
    try {
      return avatarFromGrid(*fg, material);
    } catch (const std::exception& e) {
      throwFileError(path, e.what());
    }
  }
  throwFileError(path, "holds no float grid: an avatar is a float signed-distance grid");
}

}  // namespace avatar
