// avatar diagnose: what the simulation gets wrong against measured triaxial tests, its cause and
// the gain of the extended model (diagnose/diagnosis.h), with LS-DEM runs (dem_simulator.h):
// report.json, summary.txt and per-test figures.
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/diagnosis_figures.h"
#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/dem/diagnose/observations.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"
#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace avatar::cli {
namespace {

std::vector<std::string> commaList(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int runDiagnose(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> files;
  if (args.has("measured")) files.push_back(args.text("measured"));
  for (const std::string& p : args.positional()) files.push_back(p);
  if (files.size() < 2)
    throw UsageError("give at least two measured tests: --measured FILE FILE... (.dat or .csv)");
  const std::string dir = args.text("o");
  std::vector<MeasuredTest> tests;
  for (const std::string& f : files) tests.push_back(readMeasuredTest(f));
  // Richer observations, each file given to its test: TEST=FILE,TEST=FILE... Final radius
  // profiles (imaging) and grain rotations over the test (avatar track's kinematics.csv).
  auto observations = [&](const std::string& flag, const auto& read) {
    if (!args.has(flag)) return;
    for (const std::string& item : commaList(args.text(flag))) {
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw UsageError("--" + flag +
                         " takes TEST=FILE (comma-separated), e.g. TMD7=tmd7.csv; got " + item);
      const std::string id = item.substr(0, eq);
      auto test = std::find_if(tests.begin(), tests.end(),
                               [&](const MeasuredTest& t) { return t.id == id; });
      if (test == tests.end())
        throw UsageError("--" + flag + " names test " + id +
                         ", which is not among the measured tests");
      read(item.substr(eq + 1), test->curves);
    }
  };
  observations("radius-profile", [](const std::string& path, TriaxialCurves& c) {
    c.finalRadius = readRadiusProfile(path);
  });
  observations("kinematics", [](const std::string& path, TriaxialCurves& c) {
    c.grainRotation_rad = readGrainRotations(path);
  });
  DiagnosisOptions o;
  if (args.has("calibrate")) o.calibrationTests = commaList(args.text("calibrate"));
  if (args.has("candidates")) o.candidates = commaList(args.text("candidates"));
  for (const std::string& id : o.candidates) findModel(id);  // unknown ids refused before any run
  o.realisations = std::size_t(args.number("realisations", "", true, 2));
  o.evaluationsPerParameter = std::size_t(args.number("evaluations-per-parameter", "", true, 15));
  o.maxAxialStrain = args.number("max-axial-strain", "", true, 0.15);
  // The baseline's least identified parameters profiled for their share of each discrepancy's
  // confidence (2-5 runs per parameter, test and realisation); 0: off.
  const double profiled =
      args.number("profiled-parameters", "", false, double(o.profiledParameters));
  if (!(profiled >= 0) || profiled != std::floor(profiled))
    throw UsageError("--profiled-parameters takes a count of parameters, e.g. 1 (0: off)");
  o.profiledParameters = std::size_t(profiled);
  // 0: each test at its own measured pressure (what checkpoints before the sharing hold).
  o.pressureGroupWidth = args.number("pressure-group", "", false, o.pressureGroupWidth);
  if (o.pressureGroupWidth < 0)
    throw UsageError("--pressure-group must be 0 (off) or a positive fraction, e.g. 0.1");
  o.progress = &std::cerr;
  DemSimulatorOptions so;
  so.grains = std::size_t(args.number("grains", "", true, 100));
  so.cylinderGrains = std::size_t(args.number("cylinder-grains", "", true, 300));
  so.maxIsotropicSteps =
      std::size_t(args.number("max-isotropic-steps", "", true, double(so.maxIsotropicSteps)));
  so.d50_m = args.number("d50", "m", true, so.d50_m);
  so.shape = args.text("shape", so.shape);
  // Grain information: the sand's shape statistics, or its own avatars.
  if (args.has("sand-atlas") && args.has("avatars"))
    throw UsageError("give the grains once: --sand-atlas TABLE or --avatars DIR");
  if ((args.has("sand-atlas") || args.has("avatars")) && args.has("shape"))
    throw UsageError("--shape makes generic grains; --sand-atlas and --avatars give the sand's");
  if (args.has("avatars") && args.has("d50"))
    throw UsageError("--avatars are simulated at their own size: leave out --d50");
  if (args.has("avatars") && args.has("distinct-grains"))
    throw UsageError("--avatars are simulated as given: leave out --distinct-grains");
  if (args.has("sand-atlas")) {
    so.shape = "sand";
    so.grainSource = args.text("sand-atlas");
    so.shapes = defaultDistinctGrains(so.shape);  // a sample of the table's shapes, not four
  } else if (args.has("avatars")) {
    so.shape = "given";
    so.grainSource = args.text("avatars");
  }
  so.shapes = std::size_t(args.number("distinct-grains", "", true, double(so.shapes)));
  if (so.shapes < 1) throw UsageError("--distinct-grains must be at least 1");
  // 0 packs every realisation at the porosity curve's friction (what checkpoints before the
  // per-realisation match hold).
  so.porosityTolerance = args.number("porosity-tolerance", "", false, so.porosityTolerance);
  if (so.porosityTolerance < 0)
    throw UsageError("--porosity-tolerance must be 0 (off) or a positive porosity, e.g. 0.003");
  if (args.has("void-ratio-range")) {
    const std::vector<std::string> range = commaList(args.text("void-ratio-range"));
    double lo = 0.0, hi = 0.0;
    if (range.size() != 2 || !parseExact(range[0], lo) || !parseExact(range[1], hi) ||
        !(lo > 0.0) || !(hi > lo))
      throw UsageError("--void-ratio-range takes the sand's e_min,e_max, e.g. 0.677,1.054 (got " +
                       args.text("void-ratio-range") + ")");
    so.minVoidRatio = lo;
    so.maxVoidRatio = hi;
  }
  if (args.has("shape") && so.shape != "sphere" && so.shape != "irregular")
    throw UsageError("--shape must be sphere or irregular");
  // Unset: per node for the sand's grains, per pair for generic ones (contactModeOf).
  so.contactMode = contactModeFlag(args, "contact-mode");
  auto simulator = std::make_shared<DemSimulator>(so, &std::cerr);
  const std::string grainNote = grainLibraryNote({so.shape, so.grainSource}, simulator->grains(),
                                                 so.d50_m, so.voxelsPerDiameter);
  if (!grainNote.empty()) std::cerr << "diagnose: " << grainNote;
  // Every simulation is appended to OUT/checkpoint.txt as it finishes: the same command run
  // again after a kill replays them and goes on where it stopped. Records are keyed by model and
  // test conditions, so another candidate list or calibration set reuses them too; other
  // simulator options are refused.
  SimulationCheckpoint checkpoint(dir + "/checkpoint.txt", describe(so));
  simulator->restoreState(checkpoint.state());
  if (checkpoint.recorded() > 0)
    std::cerr << "diagnose: resuming from " << checkpoint.path() << " (" << checkpoint.recorded()
              << " simulations recorded"
              << (checkpoint.droppedPartialLine() ? ", a cut last line dropped" : "") << ")\n";
  const TestSimulator simulate = checkpoint.wrap(asTestSimulator(simulator), [&] {
    for (const auto& [key, values] : simulator->state()) checkpoint.putState(key, values);
  });
  std::cerr << "diagnose: " << tests.size() << " tests, candidates";
  for (const std::string& id : o.candidates) std::cerr << " " << id;
  std::cerr << "\n";
  const Diagnosis d = diagnose(tests, simulate, o);

  std::filesystem::create_directories(dir);
  writeDiagnosisJson(dir + "/report.json", d);
  writeTextAtomically(dir + "/summary.txt", 4, [&](std::ostream& out) {
    out << d.summary;
    out << grainNote;
    for (const auto& [id, porosity] : simulator->matched())
      out << "note: " << id << " matched by relative density (e_min " << so.minVoidRatio
          << ", e_max " << so.maxVoidRatio << "): simulated at porosity " << porosity << "\n";
    for (const auto& [id, porosity] : simulator->clamped())
      out << "note: " << id << "'s porosity is beyond what the avatars pack; simulated at "
          << porosity << "\n";
  });
  writeDiagnosisFigures(dir, tests, d);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ModelFit* cause = nullptr;
  for (const ModelFit& f : d.candidates)
    if (f.id == d.cause) cause = &f;
  std::cout << d.summary;
  std::printf(
      "BENCH diagnose tests=%zu candidates=%zu simulations=%zu wall_s=%.1f cause=%s "
      "gain=%.3f replayed=%zu\n",
      tests.size(), o.candidates.size(), simulator->runs() + checkpoint.replayed(), wall,
      d.cause.c_str(), cause ? cause->gain : 0.0, checkpoint.replayed());
  return 0;
}

}  // namespace avatar::cli
