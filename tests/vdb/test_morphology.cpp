#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/morphology_io.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace avatar;

TEST_CASE("morphology text format round trip", "[vdb]") {
  const std::string dir = test::tempFolder("morph");
  const AvatarPtr a = makeEllipsoidAvatar(Eigen::Vector3d(9, 7, 5));
  writeMorphology(dir + "/a.txt", *a);
  const AvatarPtr b = readMorphology(dir + "/a.txt");
  CHECK(b->nodes() == a->nodes());
  CHECK(b->nodeCount() == a->nodeCount());
  // The same field, shifted so that the file's grid starts at index 0.
  const Eigen::Vector3i shift = b->field().loIndex() - a->field().loIndex();
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j) {
      float va, vb;
      const Eigen::Vector3i p = a->field().loIndex() + Eigen::Vector3i(5 + k, 6 + j, 7);
      a->field().value(p.x(), p.y(), p.z(), va);
      b->field().value(p.x() + shift.x(), p.y() + shift.y(), p.z() + shift.z(), vb);
      CHECK(va == vb);
    }
  CHECK(std::abs(b->volume_vox3() / a->volume_vox3() - 1.0) < 1e-12);
  CHECK((b->originIndex() - a->originIndex() - shift.cast<float>()).norm() < 1e-4f);
  // Writing it again gives the same numbers.
  writeMorphology(dir + "/b.txt", *b);
  std::ifstream fa(dir + "/a.txt"), fb(dir + "/b.txt");
  std::string la, lb;
  for (int line = 1; line <= 8; ++line) {
    std::getline(fa, la);
    std::getline(fb, lb);
    if (line == 4 || line == 5 || line >= 7) CHECK(la == lb);
  }
}

TEST_CASE("a morphology file with the wrong value count is refused", "[vdb]") {
  const std::string dir = test::tempFolder("morphbad");
  writeMorphology(dir + "/a.txt", *makeSphereAvatar(8.0));
  std::ifstream in(dir + "/a.txt");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  REQUIRE(lines.size() == 8);
  lines[7] = lines[7].substr(0, lines[7].rfind(' '));  // drop one value
  std::ofstream out(dir + "/bad.txt");
  for (const auto& l : lines) out << l << "\n";
  out.close();
  CHECK_THROWS_WITH(readMorphology(dir + "/bad.txt"),
                    Catch::Contains("bad.txt") && Catch::Contains("line 8") && Catch::Contains("expected"));
  std::ofstream(dir + "/short.txt") << lines[0] << "\n" << lines[1] << "\n";
  CHECK_THROWS_WITH(readMorphology(dir + "/short.txt"), Catch::Contains("truncated"));
}
