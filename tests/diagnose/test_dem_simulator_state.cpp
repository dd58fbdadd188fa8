// A resumed diagnosis must simulate what the interrupted one would have: the LS-DEM simulator's
// state (porosity curve, packings, clamped porosities) restored into a new simulator gives the
// same curves to the bit as the simulator that made it.
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/observations.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iterator>
#include <map>
#include <string>
#include <vector>

using namespace avatar;

namespace {

// Test T1 at `porosity` and 100 kPa, loaded only to 0.2 %: what these tests compare is the
// packing and the state kept, not the loading.
TestCondition shortTest(double porosity, double cellPressure_Pa = 1e5) {
  TestCondition test;
  test.id = "T1";
  test.porosity0 = porosity;
  test.cellPressure_Pa = cellPressure_Pa;
  test.maxAxialStrain = 0.002;
  return test;
}

}  // namespace

TEST_CASE("DEM simulator state restored gives the same runs", "[diagnose][slow]") {
  DemSimulatorOptions so;
  so.grains = 60;  // the smallest periodic cell twice the grain reach at these porosities
  // One packing (about 13 s of the test's 17): both steps of the porosity curve share it.
  so.frictionSteps = {0.0, 0.0};
  ModelSettings model;
  const TestCondition test = shortTest(0.30);  // denser than 60 spheres pack: clamped, reported
  ModelSettings stiffer = model;
  stiffer.contact.friction = 0.6;

  DemSimulator first(so);
  first(model, test, 1);  // packs the curve (whose friction-0 packing, seed 1, this test uses)
  const auto state = first.state();
  const TriaxialCurves reused = first(stiffer, test, 1);  // from the stored packing
  REQUIRE(first.clamped().count("T1") == 1);

  DemSimulator resumed(so);
  resumed.restoreState(state);
  CHECK(resumed.state() == state);
  const TriaxialCurves again = resumed(stiffer, test, 1);
  CHECK(again.axialStrain == reused.axialStrain);
  CHECK(again.stressRatio == reused.stressRatio);
  CHECK(again.volumetricStrain == reused.volumetricStrain);
  CHECK(resumed.clamped().at("T1") == first.clamped().at("T1"));
  CHECK(resumed.runs() == 1);  // nothing packed again
  // Every grain's rotation over the loading, what image tracking measures: the same again,
  // one per grain, and bounded (0.3 rad) at 0.2 % axial strain.
  REQUIRE(reused.grainRotation_rad.size() == so.grains);
  CHECK(again.grainRotation_rad == reused.grainRotation_rad);
  for (double a : reused.grainRotation_rad) CHECK((a >= 0.0 && a < 0.3));
  CHECK(quantile(reused.grainRotation_rad, 0.5) > 0.0);

  CHECK_THROWS_WITH(resumed.restoreState({{"packing@x@1@2", {1.0}}}),
                    Catch::Contains("packing@x@1@2"));
}

TEST_CASE("cylinder packings are packed once, re-settled per model and restored",
          "[diagnose][slow]") {
  DemSimulatorOptions so;
  so.grains = 60;
  // One periodic packing (the curve the compaction friction reads), frictional: 100 frictionless
  // spheres in a cylinder rearrange without end and never hold the 1 % window.
  so.frictionSteps = {0.5, 0.5};
  so.cylinderGrains = 100;
  // The rigid form: the membrane form shares the packing and the re-settling (then fits its
  // membrane as before), and only the rigid form's isotropic state is the cell pressure on every
  // side (a membrane's end rows are fixed to the platens and carry part of the pressure).
  ModelSettings rigid;
  rigid.form = "rigid";
  ModelSettings stiffer = rigid;
  stiffer.contact.normalStiffness_N_m = 3.0 * rigid.contact.normalStiffness_N_m;
  const TestCondition test = shortTest(0.40);

  DemSimulator first(so);
  first.porosityCurve(test.cellPressure_Pa);
  const std::size_t packed = first.runs();
  const TriaxialCurves soft = first(rigid, test, 1);
  CHECK(first.runs() == packed + 2);  // the cylinder packing, then the run
  const auto state = first.state();
  const TriaxialCurves stiff = first(stiffer, test, 1);
  CHECK(first.runs() == packed + 3);  // the same packing, re-settled under the stiffer law
  std::size_t cylinderKeys = 0;
  for (const auto& [key, values] : state)
    cylinderKeys += key.rfind("shuffled_cylinder_packing@", 0) == 0;
  CHECK(cylinderKeys == 1);
  // Each law's isotropic state is its own, at the cell pressure on both servos (their 1 % window
  // admits 3 % at a step).
  for (const TriaxialCurves* c : {&soft, &stiff}) {
    REQUIRE(c->size() > 1);
    CHECK(c->p_Pa.front() == Approx(test.cellPressure_Pa).epsilon(0.03));
    CHECK(std::abs(c->q_Pa.front()) < 0.06 * test.cellPressure_Pa);
  }
  CHECK(stiff.stressRatio != soft.stressRatio);
  CHECK(soft.grainRotation_rad.size() == so.cylinderGrains);  // the grains, not the walls

  DemSimulator resumed(so);
  resumed.restoreState(state);
  CHECK(resumed.state() == state);
  const TriaxialCurves again = resumed(stiffer, test, 1);
  CHECK(resumed.runs() == 1);  // nothing packed again
  CHECK(again.axialStrain == stiff.axialStrain);
  CHECK(again.stressRatio == stiff.stressRatio);
  // A packing whose porosity the state lacks (a checkpoint from before it was kept) is packed
  // again (to the bit: the same lattice, seed and law) rather than used at an unknown porosity.
  auto old = state;
  for (auto at = old.begin(); at != old.end();)
    at = at->first.rfind("shuffled_cylinder_porosity@", 0) == 0 ? old.erase(at) : std::next(at);
  REQUIRE(old.size() < state.size());
  DemSimulator fromOld(so);
  fromOld.restoreState(old);
  const TriaxialCurves repacked = fromOld(stiffer, test, 1);
  CHECK(fromOld.runs() == 2);
  CHECK(repacked.stressRatio == stiff.stressRatio);
  // Cylinders of before the seed shuffled the sizes over the lattice (their realisations were
  // one packing turned): accepted from an old checkpoint and dropped.
  DemSimulator unshuffled(so);
  unshuffled.restoreState({{"cylinder_packing@0x1.86ap+16@0@1", {0.0, 0.0, 0.0}},
                           {"cylinder_porosity@0x1.86ap+16@0@1", {0.42}}});
  CHECK(unshuffled.state().empty());
  CHECK(again.volumetricStrain == stiff.volumetricStrain);
}

TEST_CASE("a model of another shape runs on its own avatars and packings, restored apart",
          "[diagnose][slow]") {
  DemSimulatorOptions so;  // spheres
  so.grains = 80;          // irregular grains reach further than spheres: 60 leave too small a cell
  so.frictionSteps = {0.5, 0.5};  // one frictional packing: a frictionless one takes longer
  so.porosityTolerance = 0.0;     // the realisation is the curve's packing (no ramp: one packing)
  so.resettleSteps = 200;
  ModelSettings irregular;
  irregular.shape = "irregular";  // particle_shape's grains
  const TestCondition test = shortTest(0.40);

  DemSimulator spheres(so);
  const TriaxialCurves first = spheres(irregular, test, 1);
  const auto state = spheres.state();
  // Packed by the irregular simulator: its curve, its packing, nothing of the spheres'.
  CHECK(state.count("shape@irregular@porosity_curve@0x1.86ap+16") == 1);
  CHECK(state.count("porosity_curve@0x1.86ap+16") == 0);
  std::size_t irregularPackings = 0;
  for (const auto& [key, values] : state)
    irregularPackings += key.rfind("shape@irregular@packing@", 0) == 0;
  CHECK(irregularPackings == 1);
  CHECK(spheres.runs() == 2);  // one packing, one triaxial run
  // What it kept is an irregular-grain simulator's state: restored into one, it runs the same
  // curve to the bit without packing.
  DemSimulatorOptions io = so;
  io.shape = "irregular";
  DemSimulator own(io);
  std::map<std::string, std::vector<double>> inner;
  for (const auto& [key, values] : state)
    inner[key.substr(std::string("shape@irregular@").size())] = values;
  own.restoreState(inner);
  const TriaxialCurves direct = own(ModelSettings{}, test, 1);
  CHECK(direct.stressRatio == first.stressRatio);
  CHECK(direct.volumetricStrain == first.volumetricStrain);
  CHECK(own.runs() == 1);

  DemSimulator resumed(so);
  resumed.restoreState(state);
  CHECK(resumed.state() == state);
  const TriaxialCurves again = resumed(irregular, test, 1);
  CHECK(again.stressRatio == first.stressRatio);
  CHECK(resumed.runs() == 1);  // nothing packed again
  CHECK_THROWS_WITH(resumed.restoreState({{"shape@cube@porosity_curve@0x1.86ap+16", {0.4, 0.4}}}),
                    Catch::Contains("shape@cube") && Catch::Contains("sphere, irregular"));
}

TEST_CASE("a boundary candidate's cylinder is packed to its test's porosity on its own curve",
          "[diagnose][slow]") {
  DemSimulatorOptions so;
  so.grains = 60;
  so.cylinderGrains = 100;
  so.frictionSteps = {0.1, 1.0};
  DemSimulator simulator(so);
  const double pressure_Pa = 1e5;
  const std::vector<double> curve = simulator.cylinderPorosityCurve(pressure_Pa);  // seed 1
  REQUIRE(curve.back() > curve.front() + 0.01);
  const TestCondition test = shortTest(0.5 * (curve.front() + curve.back()), pressure_Pa);
  ModelSettings rigid;
  rigid.form = "rigid";
  // Seed 2 at seed 1's friction for the target packed 0.511 for 0.486: its own curve and
  // secant steps between the packings that bracket the target find 0.492 (100 grains in a
  // cylinder: porosity 0.467, 0.475, 0.492, 0.495, 0.511, 0.498 at friction 0.1, 0.22, 0.26,
  // 0.33, 0.65, 1).
  const double packed = simulator.realisationCylinderPorosity(test.porosity0, pressure_Pa, 2);
  const std::size_t runs = simulator.runs();
  simulator(rigid, test, 2);
  CHECK(simulator.runs() == runs + 1);  // the run on that packing, nothing packed
  // The periodic cell at the same frictions: denser (no wall), what the cylinder's friction was
  // read from before.
  const std::vector<double>& periodic = simulator.porosityCurve(pressure_Pa);
  INFO("cylinder curve " << curve.front() << " to " << curve.back() << ", seed 2 packs " << packed
                         << " for " << test.porosity0 << "; periodic curve " << periodic.front()
                         << " to " << periodic.back());
  CHECK(std::abs(packed - test.porosity0) < 0.01);
  CHECK(periodic.front() < curve.front() - 0.02);
  CHECK(simulator.clamped().empty());
}

TEST_CASE("DEM simulator options that change runs change what a checkpoint is valid for",
          "[diagnose]") {
  const DemSimulatorOptions defaults;
  // Options added after checkpoints existed are described only when set: old files stay valid.
  CHECK(describe(defaults).find("resettle_steps") == std::string::npos);
  CHECK(describe(defaults).find("servo_rate") == std::string::npos);
  DemSimulatorOptions shorter = defaults;
  shorter.resettleSteps = 500;
  DemSimulatorOptions faster = defaults;
  faster.maxServoRate_1_s = 100.0;
  CHECK(describe(shorter) != describe(defaults));
  CHECK(describe(faster) != describe(defaults));
  CHECK(describe(shorter) != describe(faster));
  // The per-realisation friction ramp is on by default and always described: checkpoints
  // without it hold runs at the curve's friction (or the earlier search), and are refused.
  DemSimulatorOptions unmatched = defaults;
  unmatched.porosityTolerance = 0.0;
  CHECK(describe(defaults).find("porosity_ramp") != std::string::npos);
  CHECK(describe(unmatched).find("porosity_ramp") == std::string::npos);
  // Cylinders ran at 5 /s before their strain rate was an option: a checkpoint without it holds
  // such runs, so the default (15 /s) is described and 5 /s is not.
  DemSimulatorOptions slowCylinders = defaults;
  slowCylinders.cylinderStrainRate_1_s = 5.0;
  CHECK(describe(defaults).find("cylinder_strain_rate_1_s") != std::string::npos);
  CHECK(describe(slowCylinders).find("cylinder_strain_rate_1_s") == std::string::npos);
  // Contacts per pair (every run before the option) not described; per node, the sand's grains'
  // default, described. Generic grains stay per pair unless asked.
  CHECK(contactModeOf(defaults) == ContactMode::PerPair);
  DemSimulatorOptions irregular = defaults;
  irregular.shape = "irregular";
  CHECK(contactModeOf(irregular) == ContactMode::PerPair);
  DemSimulatorOptions sand = defaults;
  sand.shape = "sand";
  CHECK(contactModeOf(sand) == ContactMode::PerNode);
  sand.shape = "given";
  CHECK(contactModeOf(sand) == ContactMode::PerNode);
  sand.contactMode = ContactMode::PerPair;
  CHECK(contactModeOf(sand) == ContactMode::PerPair);
  DemSimulatorOptions perNode = defaults;
  perNode.contactMode = ContactMode::PerNode;
  DemSimulatorOptions perPair = defaults;
  perPair.contactMode = ContactMode::PerPair;
  CHECK(describe(perPair) == describe(defaults));
  CHECK(describe(perNode) == describe(defaults) + " contact per_node");
  // Grains other than spheres step at their turning radius's critical step since 2026-12-21:
  // checkpoints of such grains from before it hold runs at a shorter step.
  CHECK(describe(defaults).find("time_step turning_radius") == std::string::npos);
  CHECK(describe(irregular).find("time_step turning_radius") != std::string::npos);
  // So do a particle_shape candidate's irregular grains inside a sphere diagnosis: its records
  // carry the step in their key (the options line describes the simulator's own grains only).
  ModelSettings own, candidate;
  candidate.shape = "irregular";
  const TestCondition test = shortTest(0.4);
  const std::string token = ";step=turning_radius";
  CHECK(SimulationCheckpoint::key(own, test, 1).find(token) == std::string::npos);
  CHECK(SimulationCheckpoint::key(candidate, test, 1).find(token) != std::string::npos);
  candidate.shape = "sphere";
  CHECK(SimulationCheckpoint::key(candidate, test, 1).find(token) == std::string::npos);
}

TEST_CASE("each realisation is densified to the test's porosity by the friction ramp",
          "[diagnose][slow]") {
  // Without the ramp, seed 2 at the curve's compaction friction missed this mid-curve target by
  // 0.0166, and a search over compaction frictions (6 packings) by 0.009.
  DemSimulatorOptions so;
  so.grains = 60;
  so.frictionSteps = {0.0, 0.5};
  DemSimulator simulator(so);
  const double pressure_Pa = 1e5;
  const std::vector<double>& curve = simulator.porosityCurve(pressure_Pa);  // seed 1
  REQUIRE(curve.back() > curve.front() + 0.01);
  const uint32_t seed = 2;
  // A dense and a loose target: the dense one needs the ramp to go on at friction 0.
  for (double along : {0.25, 0.75}) {
    const double target = curve.front() + along * (curve.back() - curve.front());
    const double packed = simulator.realisationPorosity(target, pressure_Pa, seed);
    INFO("target " << target << " (curve " << curve.front() << " to " << curve.back()
                   << "), packed " << packed);
    CHECK(std::abs(packed - target) <= 0.002);
  }
}

TEST_CASE("relative density maps the sand's void ratio range onto the avatars' porosity reach",
          "[diagnose]") {
  const auto porosityOfVoidRatio = [](double e) { return e / (1.0 + e); };
  // Karlsruhe fine sand's e_min, e_max; the avatars pack 0.36 (densest) to 0.42 (loosest).
  const double eMin = 0.677, eMax = 1.054;
  CHECK(porosityAtRelativeDensity(porosityOfVoidRatio(eMax), eMin, eMax, 0.36, 0.42) ==
        Approx(0.42).margin(1e-12));
  CHECK(porosityAtRelativeDensity(porosityOfVoidRatio(eMin), eMin, eMax, 0.36, 0.42) ==
        Approx(0.36).margin(1e-12));
  // Linear in I_D: TMD8's e0 0.8589 is I_D (1.054 - 0.8589) / 0.377 = 0.5175.
  CHECK(porosityAtRelativeDensity(porosityOfVoidRatio(0.8589), eMin, eMax, 0.36, 0.42) ==
        Approx(0.42 - 0.5175 * 0.06).margin(1e-4));

  DemSimulatorOptions so;
  so.grains = 60;
  so.frictionSteps = {0.0, 0.5};
  CHECK(describe(so).find("void_ratio_range") == std::string::npos);  // old checkpoints hold
  DemSimulator plain(so);
  plain.restoreState({{"porosity_curve@100000", {0.36, 0.42}}});
  CHECK(plain.simulatedPorosity(0.45, 1e5) == 0.45);  // off: the measured porosity

  so.minVoidRatio = eMin;
  so.maxVoidRatio = eMax;
  CHECK(describe(so).find("void_ratio_range") != std::string::npos);
  DemSimulator matched(so);
  // The curve as a checkpoint holds it (packing it would be two 60-grain packings): its
  // extremes, whichever friction packed them, are the reach.
  matched.restoreState({{"porosity_curve@100000", {0.42, 0.36}}, {"matched@T1", {0.39}}});
  CHECK(matched.matched().at("T1") == 0.39);  // a resumed diagnosis's summary notes it
  CHECK(matched.state().at("matched@T1") == std::vector<double>{0.39});
  CHECK(matched.simulatedPorosity(porosityOfVoidRatio(eMax), 1e5) == Approx(0.42));
  CHECK(matched.simulatedPorosity(porosityOfVoidRatio(eMin), 1e5) == Approx(0.36));
  CHECK(matched.simulatedPorosity(porosityOfVoidRatio(0.8589), 1e5) ==
        Approx(0.42 - 0.5175 * 0.06).margin(1e-4));
  CHECK(matched.runs() == 0);  // nothing packed
  // The cylinder on its own reach (its porosity per compaction friction, seed 1, as a checkpoint
  // holds it): its wall keeps it looser than the periodic cell.
  matched.restoreState({{"shuffled_cylinder_porosity@0x1.86ap+16@0@1", {0.41}},
                        {"shuffled_cylinder_porosity@0x1.86ap+16@500@1", {0.47}},
                        {"cylinder_matched@T1", {0.44}}});
  CHECK(matched.cylinderPorosityCurve(1e5) == std::vector<double>{0.41, 0.47});
  CHECK(matched.cylinderPorosity(porosityOfVoidRatio(eMax), 1e5) == Approx(0.47));
  CHECK(matched.cylinderPorosity(porosityOfVoidRatio(eMin), 1e5) == Approx(0.41));
  CHECK(matched.cylinderPorosity(porosityOfVoidRatio(0.8589), 1e5) ==
        Approx(0.47 - 0.5175 * 0.06).margin(1e-4));
  CHECK(plain.cylinderPorosity(0.45, 1e5) == 0.45);  // off: the measured porosity
  CHECK(matched.matched().at("T1 (cylinder)") == 0.44);
  CHECK(matched.runs() == 0);
  // A model of another shape's match, noted apart (the particle_shape candidate's).
  matched.restoreState({{"shape@irregular@matched@T1", {0.33}}});
  CHECK(matched.matched().at("T1 (irregular avatars)") == 0.33);
  CHECK(matched.matched().at("T1") == 0.39);
  CHECK(matched.state().at("shape@irregular@matched@T1") == std::vector<double>{0.33});
}

TEST_CASE("a porosity curve that cannot be packed fails its pressure's runs at once",
          "[diagnose]") {
  DemSimulatorOptions so;
  so.maxIsotropicSteps = 10;  // no packing reaches the cell pressure in ten steps
  CHECK_THAT(describe(so), Catch::Contains("isotropic_steps 10"));
  CHECK_THAT(describe(DemSimulatorOptions{}), !Catch::Contains("isotropic_steps"));
  DemSimulator simulator(so);
  // Named: Catch's && keeps references to its parts.
  const auto curve = Catch::Contains("the porosity curve at 100000");
  const auto steps = Catch::Contains("in 10 steps");
  const auto flag = Catch::Contains("--max-isotropic-steps");
  const auto fails = curve && steps && flag;
  CHECK_THROWS_WITH(simulator(ModelSettings{}, shortTest(0.40), 1), fails);
  const std::size_t tried = simulator.runs();
  CHECK(tried == 1);  // the curve's first packing
  // Again, for another test at that pressure: the same error, nothing packed (a curve of 300
  // sand-like grains took 15 minutes per try), and nothing of it in the state.
  CHECK_THROWS_WITH(simulator(ModelSettings{}, shortTest(0.45), 2), fails);
  CHECK(simulator.runs() == tried);
  CHECK(simulator.state().empty());
}
