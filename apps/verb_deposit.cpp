// avatar deposit: grains falling into a box and settling, with the run's outputs (time series,
// VTK, checkpoints, final state, scene .vdb) and resume from a checkpoint.
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/dem_output.h"
#include "avatar/vdb/morphology_io.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace avatar::cli {

int runDeposit(int argc, char** argv) {
  const Args args(argc, argv, 2, {"force-time-step"});
  const std::string dir = args.text("o");
  const double diameter_m = args.number("diameter", "m", true, 1.2e-3);
  const double voxels = args.number("voxels-per-diameter", "voxels", true, 12.0);
  const std::string shape = args.text("shape", "irregular");
  AvatarOptions ao;
  ao.material.voxelSize_m = diameter_m / voxels;
  ao.material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  std::vector<AvatarPtr> library;
  const int shapes = int(args.number("shapes", "distinct avatars", true, 8.0));
  for (int s = 1; s <= shapes; ++s) {
    if (shape == "irregular")
      library.push_back(makeIrregularGrain(voxels, uint32_t(s), ao));
    else if (shape == "sphere")
      library.push_back(makeSphereAvatar(voxels, ao));
    else
      throw UsageError("--shape must be irregular or sphere");
  }
  BoxDepositionOptions o;
  o.grains = std::size_t(args.number("grains", "count", true, 500.0));
  o.grainsAcross = std::size_t(args.number("across", "grains along x and y", true, 10.0));
  o.contact.normalStiffness_N_m = args.number("kn", "N/m", true, 20.0);
  o.contact.shearStiffness_N_m = args.number("ks", "N/m", false, 15.0);
  o.contact.friction = args.number("mu", "friction coefficient", false, 0.5);
  o.timeStep_s = args.number("dt", "s (0 = critical estimate)", false, 0.0);
  o.seed = uint32_t(args.number("seed", "integer", false, 1.0));
  o.mode = contactModeFlag(args, "mode").value_or(ContactMode::PerNode);
  o.allowUnstableTimeStep = args.has("force-time-step");
  Simulation sim = makeBoxDeposition(library, o);
  std::filesystem::create_directories(dir + "/avatars");
  if (args.has("resume")) {
    sim.loadCheckpoint(args.text("resume"));
    std::cerr << "resumed at step " << sim.stepCount() << "\n";
  }
  const std::size_t total = std::size_t(args.number("steps", "steps", true, 20000.0));
  const std::size_t every = std::size_t(args.number("output-every", "steps", true, 2000.0));
  TimeSeries series;
  GrainVtkWriter vtk;
  Simulation::RunOptions ro;
  ro.steps = total > sim.stepCount() ? total - sim.stepCount() : 0;
  ro.checkpointPath = dir + "/checkpoint.bin";
  ro.checkpointEvery = std::size_t(args.number("checkpoint-every", "steps", true, 5000.0));
  ro.progress = &std::cerr;
  ro.everyStep = [&](const Simulation& s) {
    if (s.stepCount() % 100 == 0) series.record(s);
    if (s.stepCount() % every == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "%08llu.vtk",
                    static_cast<unsigned long long>(s.stepCount()));
      vtk.write(dir + "/grains_" + name, s);
      writeContactsVtk(dir + "/contacts_" + name, s);
      series.write(dir + "/timeseries.csv");
    }
  };
  std::cerr << sim.bodies().size() << " grains, time step " << sim.options().timeStep_s
            << " s (critical estimate " << sim.criticalTimeStep_s() << " s)\n";
  sim.run(ro);
  series.record(sim);
  series.write(dir + "/timeseries.csv");
  std::map<const Avatar*, std::string> ids;
  for (std::size_t a = 0; a < library.size(); ++a) {
    ids[library[a].get()] = "shape" + std::to_string(a);
    writeMorphology(dir + "/avatars/shape" + std::to_string(a) + ".txt", *library[a]);
  }
  writeGrainState(dir + "/final_state.txt",
                  grainState(sim, [&](const Avatar* a) { return ids.at(a); }));
  if (args.has("scene-vdb"))
    writeSceneVdb(dir + "/scene.vdb", placedGrains(sim), args.number("scene-vdb", "m", true));
  double weight = 0.0;
  for (const Body& b : sim.bodies()) weight += b.mass_kg * o.gravity_m_s2;
  std::printf(
      "DEPOSIT grains=%zu steps=%llu time_s=%.4f kinetic_J=%.3e floor_force_N=%.6g weight_N=%.6g "
      "contacts=%zu\n",
      sim.bodies().size(), static_cast<unsigned long long>(sim.stepCount()), sim.time_s(),
      sim.kineticEnergy_J(), -sim.wallForce_N(0).z(), weight, sim.statistics().contacts);
  return 0;
}

}  // namespace avatar::cli
