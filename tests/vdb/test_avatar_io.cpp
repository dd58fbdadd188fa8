#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/float_grid.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <fstream>

using namespace avatar;

namespace {
void requireSameAvatar(const Avatar& a, const Avatar& b) {
  REQUIRE(a.field() == b.field());
  REQUIRE(a.field().toBytes() == b.field().toBytes());
  REQUIRE(a.nodes() == b.nodes());
  REQUIRE(a.originIndex() == b.originIndex());
  REQUIRE(a.volume_vox3() == b.volume_vox3());
  REQUIRE(a.massProperties().principalMoments_vox5 == b.massProperties().principalMoments_vox5);
  REQUIRE(a.voxelSize_m() == b.voxelSize_m());
  REQUIRE(a.material().density_kg_m3 == b.material().density_kg_m3);
  REQUIRE(a.boundingRadius_vox() == b.boundingRadius_vox());
  REQUIRE(a.sphereRadius_vox() == b.sphereRadius_vox());
}
}  // namespace

TEST_CASE(".vdb round trip is bit-exact", "[vdb]") {
  const std::string dir = test::tempFolder("io");
  AvatarOptions o;
  o.material.voxelSize_m = 1.47e-5;
  o.material.density_kg_m3 = 2600.0;
  const AvatarPtr a = makeSuperquadricAvatar(Eigen::Vector3d(9, 7, 5), 0.7, 0.9, o);
  writeAvatarVdb(dir + "/a.vdb", *a);
  const AvatarPtr b = readAvatarVdb(dir + "/a.vdb");
  requireSameAvatar(*a, *b);
  writeAvatarVdb(dir + "/b.vdb", *b);
  requireSameAvatar(*b, *readAvatarVdb(dir + "/b.vdb"));
  // What VDB tools see is the same field: a level set in voxel units, world = avatar frame.
  const auto grid = avatarToGrid(*a);
  CHECK(grid->getGridClass() == openvdb::GRID_LEVEL_SET);
  float v;
  REQUIRE(a->field().value(0, 0, 6, v) == grid->tree().isValueOn(openvdb::Coord(0, 0, 6)));
}

TEST_CASE("a sphere avatar reads back as a sphere (the narrow phase's closed form)", "[vdb]") {
  const std::string dir = test::tempFolder("io-sphere");
  const AvatarPtr s = makeSphereAvatar(12.0);
  CHECK(s->sphereRadius_vox() == 6.f);
  writeAvatarVdb(dir + "/s.vdb", *s);
  const AvatarPtr back = readAvatarVdb(dir + "/s.vdb");
  requireSameAvatar(*s, *back);
  CHECK(back->isSphere());
  // Any other shape is not one (the superquadric's round trip above keeps its 0).
  CHECK_FALSE(makeEllipsoidAvatar(Eigen::Vector3d(6, 6, 6))->isSphere());
}

TEST_CASE("vdb_print opens an avatar file", "[vdb][tools]") {
  if (std::system("command -v vdb_print > /dev/null 2>&1") != 0) {
    WARN("vdb_print (package libopenvdb-tools) is not installed: skipped");
    return;
  }
  const std::string dir = test::tempFolder("vdbprint");
  writeAvatarVdb(dir + "/s.vdb", *makeSphereAvatar(12.0));
  CHECK(std::system(("vdb_print -l " + dir + "/s.vdb > " + dir + "/out.txt 2>&1").c_str()) == 0);
  std::ifstream in(dir + "/out.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("avatar") != std::string::npos);
  CHECK(text.find("level set") != std::string::npos);
}

TEST_CASE("a level set from another VDB tool becomes an avatar", "[vdb]") {
  ensureOpenVdbInitialized();
  // OpenVDB's own sphere, radius 0.1 m at 0.01 m voxels (10 voxels), values in metres.
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.1f, openvdb::Vec3f(0.f), 0.01f, 4.f);
  AvatarMaterial m;
  m.voxelSize_m = 0.01;
  const AvatarPtr a = avatarFromGrid(*grid, &m);
  CHECK(std::abs(a->volume_vox3() / (4.0 / 3.0 * M_PI * 1000.0) - 1.0) < 0.01);
  CHECK_THROWS_WITH(avatarFromGrid(*grid), Catch::Contains("no avatar metadata"));
}

TEST_CASE("bad .vdb input gives a clear error naming the file", "[vdb]") {
  const std::string dir = test::tempFolder("badio");
  CHECK_THROWS_WITH(readAvatarVdb(dir + "/missing.vdb"), Catch::Contains("missing.vdb") && Catch::Contains("cannot open"));
  // Truncated file.
  writeAvatarVdb(dir + "/good.vdb", *makeSphereAvatar(10.0));
  {
    std::ifstream in(dir + "/good.vdb", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/truncated.vdb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  CHECK_THROWS_WITH(readAvatarVdb(dir + "/truncated.vdb"), Catch::Contains("truncated.vdb") && Catch::Contains("truncated"));
  std::ofstream(dir + "/junk.vdb") << "not a vdb file";
  CHECK_THROWS_WITH(readAvatarVdb(dir + "/junk.vdb"), Catch::Contains("junk.vdb") && Catch::Contains("not a readable"));
  // A fog volume is not a signed-distance field.
  {
    ensureOpenVdbInitialized();
    auto fog = openvdb::FloatGrid::create(0.f);
    fog->setGridClass(openvdb::GRID_FOG_VOLUME);
    fog->tree().setValue(openvdb::Coord(1, 2, 3), 1.f);
    openvdb::io::File f(dir + "/fog.vdb");
    f.write(openvdb::GridPtrVec{fog});
    f.close();
  }
  CHECK_THROWS_WITH(readAvatarVdb(dir + "/fog.vdb"), Catch::Contains("fog.vdb") && Catch::Contains("not a signed-distance"));
}

TEST_CASE("a failed write leaves no partial file", "[vdb]") {
  const std::string dir = test::tempFolder("atomic");
  const std::string target = dir + "/no-such-folder/a.vdb";
  CHECK_THROWS(writeAvatarVdb(target, *makeSphereAvatar(8.0)));
  CHECK_FALSE(std::filesystem::exists(target));
  CHECK(std::filesystem::is_empty(dir));
}
