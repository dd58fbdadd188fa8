// The registry of model extensions: the baseline first, the four required mechanisms and particle
// shape, each
// turning its parameters into the model it names, with a valid calibration box.
#include "avatar/dem/contact_model.h"
#include "avatar/dem/diagnose/mechanisms.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace avatar;

TEST_CASE("model registry: baseline, the four mechanisms and particle shape", "[diagnose]") {
  const std::vector<Mechanism>& models = modelRegistry();
  REQUIRE(models.front().id == "baseline");
  std::set<std::string> ids;
  for (const Mechanism& m : models) {
    ids.insert(m.id);
    const ParameterBox box = parameterBox(m);
    REQUIRE(box.dimensions() == m.parameters.size());
    std::vector<double> middle;
    for (std::size_t a = 0; a < box.dimensions(); ++a) {
      CHECK(box.upper[a] > box.lower[a]);
      middle.push_back(box.logScale[a] ? std::sqrt(box.lower[a] * box.upper[a])
                                       : 0.5 * (box.lower[a] + box.upper[a]));
    }
    const ModelSettings s = m.settings(middle);
    // Every model's contact law is one the registry of laws accepts.
    CHECK_NOTHROW(makeNormalLaw(s.contact));
    CHECK_NOTHROW(makeTangentialLaw(s.contact));
    CHECK(m.needsCylinder == (s.form != "periodic"));
  }
  for (const char* id :
       {"baseline", "hertz", "rolling_resistance", "membrane", "platen_rotation", "particle_shape"})
    CHECK(ids.count(id) == 1);
  CHECK(findModel("hertz").settings({1e9, 0.5}).contact.normalLaw == "hertz");
  CHECK(findModel("rolling_resistance").settings({1e4, 0.5, 0.1}).contact.rollingFriction == 0.1);
  CHECK(findModel("platen_rotation").settings({1e4, 0.5}).platenTilts);
  CHECK_FALSE(findModel("membrane").settings({1e4, 0.5}).platenTilts);
  CHECK(extraParameters(findModel("rolling_resistance")) == 1);
  CHECK(extraParameters(findModel("hertz")) == 0);
  // Only particle_shape changes the grains; the others run the simulator's own.
  for (const Mechanism& m : models)
    CHECK(m.settings(std::vector<double>(m.parameters.size(), 0.5)).shape ==
          (m.id == "particle_shape" ? "irregular" : ""));
  CHECK(extraParameters(findModel("particle_shape")) == 0);
  CHECK_THROWS_WITH(findModel("breakage"),
                    Catch::Contains("breakage") && Catch::Contains("rolling_resistance"));
}
