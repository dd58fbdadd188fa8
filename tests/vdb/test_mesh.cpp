#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/mesh_io.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

#include <fstream>

using namespace avatar;

namespace {
/// A closed box mesh [0,a]x[0,b]x[0,c] as OBJ text.
std::string boxObj(double a, double b, double c, bool dropFace) {
  std::ostringstream o;
  for (int v = 0; v < 8; ++v) o << "v " << (v & 1 ? a : 0) << " " << (v & 2 ? b : 0) << " " << (v & 4 ? c : 0) << "\n";
  const int f[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (int i = 0; i < (dropFace ? 5 : 6); ++i) o << "f " << f[i][0] << " " << f[i][1] << " " << f[i][2] << " " << f[i][3] << "\n";
  return o.str();
}
}  // namespace

TEST_CASE("a box mesh gives the box's volume and inertia", "[vdb]") {
  const std::string dir = test::tempFolder("mesh");
  // Faces at quarter-voxel offsets from the voxel centres once centred (+-10.25, +-7.25, +-5.25):
  // a sharp edge lying exactly on voxel centres would count a quarter voxel too much per unit of
  // edge length (the Heaviside sees half of a voxel that is a quarter inside).
  std::ofstream(dir + "/box.obj") << boxObj(20.5, 14.5, 10.5, false);
  const TriangleMesh mesh = readMesh(dir + "/box.obj");
  CHECK(mesh.vertices.size() == 8);
  const double V = 20.5 * 14.5 * 10.5;
  CHECK(std::abs(enclosedVolume(mesh)) == Approx(V));
  const AvatarPtr a = makeMeshAvatar(mesh);
  // The smoothed Heaviside over-counts at sharp edges: level sets grow by (pi/2) s L outside an
  // edge of length L and shrink by 2 s L inside, so the bias is (pi/2 + 2) L (1/12 - 1/(2 pi^2))
  // eps^2 = 21 voxel^3 here (0.7 %), which the curvature correction (for smooth grains) does not
  // remove. 1.5 % covers it plus lattice aliasing.
  CHECK(a->volume_vox3() == Approx(V).epsilon(0.015));
  const double Ix = V * (14.5 * 14.5 + 10.5 * 10.5) / 12.0;
  CHECK(a->massProperties().principalMoments_vox5[0] == Approx(Ix).epsilon(0.03));
}

TEST_CASE("a mesh that is not closed is refused", "[vdb]") {
  const std::string dir = test::tempFolder("meshopen");
  std::ofstream(dir + "/open.obj") << boxObj(10, 10, 10, true);
  CHECK_THROWS_WITH(makeMeshAvatar(readMesh(dir + "/open.obj")), Catch::Contains("not closed"));
  CHECK_THROWS_WITH(makeMeshAvatarInFrame(readMesh(dir + "/open.obj"), FramePose{}), Catch::Contains("not closed"));
  std::ofstream(dir + "/x.ply") << "ply";
  CHECK_THROWS_WITH(readMesh(dir + "/x.ply"), Catch::Contains("x.ply") && Catch::Contains("unknown mesh format"));
}

TEST_CASE("binary and ASCII STL read the same triangles", "[vdb]") {
  const std::string dir = test::tempFolder("stl");
  const TriangleMesh m = starShapedMesh([](const Eigen::Vector3d&) { return 5.0; }, 4);
  {
    std::ofstream a(dir + "/m_ascii.stl");
    a << "solid m\n";
    for (const auto& t : m.triangles) {
      a << "facet normal 0 0 0\nouter loop\n";
      for (int c : t) a << "vertex " << float(m.vertices[std::size_t(c)].x()) << " " << float(m.vertices[std::size_t(c)].y()) << " " << float(m.vertices[std::size_t(c)].z()) << "\n";
      a << "endloop\nendfacet\n";
    }
    a << "endsolid m\n";
    std::ofstream b(dir + "/m_bin.stl", std::ios::binary);
    char header[80] = {};
    b.write(header, 80);
    const uint32_t n = uint32_t(m.triangles.size());
    b.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : m.triangles) {
      float rec[12] = {};
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = float(m.vertices[std::size_t(t[std::size_t(c)])][k]);
      b.write(reinterpret_cast<const char*>(rec), 48);
      const uint16_t attr = 0;
      b.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  const TriangleMesh bin = readMesh(dir + "/m_bin.stl"), asc = readMesh(dir + "/m_ascii.stl");
  CHECK(bin.triangles.size() == m.triangles.size());
  CHECK(openEdgeCount(bin) == 0);
  CHECK(enclosedVolume(bin) == Approx(enclosedVolume(m)).epsilon(1e-5));
  CHECK(enclosedVolume(asc) == Approx(enclosedVolume(m)).epsilon(1e-4));
}
