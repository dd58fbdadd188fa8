#include "avatar/vdb/shape/sand_grains.h"

#include "../../data_paths.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

using namespace avatar;

TEST_CASE("shape statistics of a sphere and an ellipsoid", "[vdb]") {
  const ShapeStatistics s = shapeStatistics(*makeSphereAvatar(20.0));
  CHECK(s.sphericity == Approx(1.0).epsilon(0.02));
  CHECK(s.convexity == Approx(1.0).epsilon(0.01));
  CHECK(s.flatness == Approx(1.0).epsilon(0.01));
  const ShapeStatistics e = shapeStatistics(*makeEllipsoidAvatar(Eigen::Vector3d(14, 10, 6)));
  CHECK(e.flatness == Approx(0.6).epsilon(0.02));
  CHECK(e.elongation == Approx(10.0 / 14.0).epsilon(0.02));
  CHECK(e.L == Approx(28.0).epsilon(0.02));
  CHECK(e.convexity == Approx(1.0).epsilon(0.01));
  // Sphericity of this ellipsoid from its closed-form area (Knud Thomsen's formula, 1 %).
  const double p = 1.6075, a = 14, b = 10, c = 6;
  const double area = 4 * M_PI * std::pow((std::pow(a * b, p) + std::pow(a * c, p) + std::pow(b * c, p)) / 3, 1 / p);
  const double exact = std::cbrt(M_PI) * std::pow(6 * 4.0 / 3 * M_PI * a * b * c, 2.0 / 3) / area;
  CHECK(e.sphericity == Approx(exact).epsilon(0.03));
}

TEST_CASE("sand-like grains match the Sand Atlas medians within 10 %", "[vdb][data][slow]") {
  for (const char* name : {"hostun-0000005.csv", "ottawa-0000008.csv"}) {
    const std::string path = test::sandAtlasPath(name);
    if (path.empty()) {
      WARN("Sand Atlas table " << name << " not found (set AVATAR_MEASURED_DATA): skipped");
      continue;
    }
    const std::vector<SandAtlasGrain> table = readSandAtlas(path);
    const ShapeMedians target = medians(table);
    const SandGrainModel model = calibrateSandGrains(table, 16, 1);
    // Fresh grains (not those used to calibrate), built as avatars and measured as the atlas does.
    std::vector<double> f, e, s, c;
    for (uint64_t g = 0; g < 16; ++g) {
      const ShapeStatistics st = shapeStatistics(*makeSandGrain(model, 20.0, 1000 + g));
      f.push_back(st.flatness);
      e.push_back(st.elongation);
      s.push_back(st.sphericity);
      c.push_back(st.convexity);
    }
    INFO(name << ": roughness " << model.roughness << ", spectral slope " << model.spectralSlope);
    CHECK(std::abs(median(f) / target.flatness - 1.0) < 0.10);
    CHECK(std::abs(median(e) / target.elongation - 1.0) < 0.10);
    CHECK(std::abs(median(s) / target.sphericity - 1.0) < 0.10);
    CHECK(std::abs(median(c) / target.convexity - 1.0) < 0.10);
  }
}

TEST_CASE("a table without the shape columns is refused", "[vdb]") {
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/avatar-not-atlas.csv";
  { std::ofstream(path) << "a,b,c\n1,2,3\n"; }
  CHECK_THROWS_WITH(readSandAtlas(path), Catch::Contains("not-atlas.csv") && Catch::Contains("no column named"));
}
