// avatar step-bench: seconds per LS-DEM step on an assembly at rest, or (--generate) writing
// such an assembly: a dense periodic packing of the Yade reference superellipsoid.
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/periodic_packing.h"
#include "avatar/dem/resident_memory.h"
#include "avatar/dem/specimen_folder.h"
#include "avatar/dem/step_benchmark.h"
#include "avatar/vdb/morphology_io.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace avatar::cli {
namespace {

ContactParameters contactFromFlags(const Args& args) {
  ContactParameters p;  // defaults: the Yade reference (linear, Coulomb)
  p.normalStiffness_N_m = args.number("kn", "N/m", true, 1e5);
  p.shearStiffness_N_m = args.number("ks", "N/m", false, 7e4);
  p.friction = args.number("mu", "friction coefficient", false, 0.3);
  return p;
}

int generate(const Args& args) {
  const int grains = int(args.number("generate", "grains", true));
  const int cells = int(args.number("cells", "voxels across the largest axis", true));
  const std::string dir = args.text("o");
  const int copies = grains > 4000 ? (grains + 1999) / 2000 : 1;
  if (grains % copies != 0)
    throw UsageError("--generate above 4000 must be a multiple of " + std::to_string(copies));
  // Pack with coarse avatars (10 cells, about 100 nodes): the packing is in metres and holds for
  // any resolution of the same shapes.
  const std::string shape = args.text("shape", "superellipsoid");
  if (shape != "superellipsoid" && shape != "irregular")
    throw UsageError("--shape must be superellipsoid or irregular");
  const int shapes =
      shape == "irregular" ? int(args.number("shapes", "distinct grains", true, 8.0)) : 1;
  const std::size_t nodes = std::size_t(args.number("nodes", "nodes per grain", false, 0.0));
  std::vector<AvatarPtr> avatars, coarse;
  std::vector<std::string> ids;
  for (int k = 0; k < shapes; ++k) {
    const uint32_t seed = uint32_t(k + 1);
    const bool irregular = shape == "irregular";
    avatars.push_back(irregular ? benchIrregularGrain(cells, seed, nodes)
                                : benchSuperellipsoid(cells, nodes));
    coarse.push_back(irregular ? benchIrregularGrain(10, seed, 100) : benchSuperellipsoid(10, 100));
    ids.push_back(shapes == 1 ? std::string("grain") : "grain" + std::to_string(k));
  }
  PeriodicPackingOptions po;
  po.grains = std::size_t(grains / copies);
  po.contact = contactFromFlags(args);
  po.timeStep_s = args.number("dt", "s", true, 4.14e-5);
  po.pressure_Pa = args.number("pressure", "Pa", true, 1e4);
  po.seed = uint32_t(args.number("seed", "integer", false, 1.0));
  po.progress = &std::cerr;
  PeriodicPacking packing = packPeriodic(coarse, ids, po);
  if (copies > 1) packing.state = tilePeriodic(packing.state, tileCounts(copies));
  std::filesystem::create_directories(dir + "/avatars");
  for (std::size_t k = 0; k < avatars.size(); ++k)
    writeMorphology(dir + "/avatars/" + ids[k] + ".txt", *avatars[k]);
  writeGrainState(dir + "/state.txt", packing.state);
  std::printf(
      "PACKING grains=%zu cells=%d nodes_per_grain=%zu coordination=%.2f solid_fraction=%.3f "
      "pressure_Pa=%.0f steps=%zu\n",
      packing.state.grains.size(), cells, avatars[0]->nodeCount(), packing.coordination,
      packing.solidFraction, packing.pressure_Pa, packing.steps);
  std::printf(
      "run: avatar step-bench --avatars %s/avatars --state %s/state.txt --voxel-size %.9g --steps "
      "20 --threads 1\n",
      dir.c_str(), dir.c_str(), avatars[0]->voxelSize_m());
  return 0;
}

}  // namespace

int runStepBench(int argc, char** argv) {
  const Args args(argc, argv, 2,
                  {"per-node", "distinct-avatars", "force-time-step", "level-set-spheres"});
  if (args.has("generate")) return generate(args);
  const int threads = int(args.number("threads", "count", true, 1.0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  const std::size_t before = residentBytes();
  AvatarOptions ao;
  ao.material.voxelSize_m =
      args.number("voxel-size", "metres per voxel of the morphology files", true);
  ao.material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  const std::map<std::string, AvatarPtr> avatars =
      readAvatarFolder(args.text("avatars"), {&ao, "--voxel-size M"});
  const GrainState state = readGrainState(args.text("state"));
  SimulationOptions so;
  so.contact = contactFromFlags(args);
  so.timeStep_s = args.number("dt", "s", true, 4.14e-5);
  so.narrowPhase.mode = args.has("per-node") ? ContactMode::PerNode : ContactMode::PerPair;
  so.allowUnstableTimeStep = args.has("force-time-step");
  // Sphere avatars (the membrane's) through their level sets, as before the closed form: the
  // same run's cost both ways.
  so.narrowPhase.analyticSpheres = !args.has("level-set-spheres");
  if (args.has("membrane-specimen")) {
    // The 2018 study's size: grains cut from the packing, inside a membrane, between platens.
    const std::size_t grains = std::size_t(args.number("membrane-specimen", "grains", true));
    const std::size_t spheres = std::size_t(args.number("membrane-spheres", "spheres", true, 5760));
    MembraneSpecimen specimen = membraneSpecimen(state, avatars, grains, spheres, so,
                                                 args.number("pressure", "Pa", true, 1e4));
    const StepBenchResult r =
        timeSteps(*specimen.simulation, std::size_t(args.number("steps", "steps", true, 20.0)));
    std::printf(
        "BENCH triaxial_step grains=%zu membrane_spheres=%zu threads=%d s_per_step=%.4f "
        "rss_mb=%.0f contacts=%zu coordination=%.2f nodes_per_grain=%.0f spheres=%s\n",
        grains, specimen.membrane->spheres(), threads, r.secondsPerStep,
        double(residentBytes()) / 1048576.0, r.touchingPairs,
        2.0 * double(r.touchingPairs) / double(grains), r.nodesPerGrain,
        so.narrowPhase.analyticSpheres ? "closed_form" : "level_set");
    return 0;
  }
  Simulation sim(bodiesFromState(state, avatars, args.has("distinct-avatars")), so);
  if (state.periodicCell_m) {
    PeriodicCell cell;
    cell.enabled = true;
    cell.size_m = *state.periodicCell_m;
    sim.setPeriodicCell(cell);
  }
  const StepBenchResult r = timeSteps(sim, std::size_t(args.number("steps", "steps", true, 20.0)));
  const double bytesPerGrain = double(residentBytes() - before) / double(r.grains);
  std::printf(
      "BENCH step grains=%zu nodes_per_grain=%.0f threads=%d contacts=%zu s_per_step=%.5f "
      "ns_per_node_check=%.1f "
      "bytes_per_grain=%.0f mode=%s coordination=%.2f avatars=%s candidate_pairs=%zu "
      "checked_pairs=%.0f ns_per_checked_pair=%.0f\n",
      r.grains, r.nodesPerGrain, threads, r.touchingPairs, r.secondsPerStep,
      1e9 * r.secondsPerStep / std::max(1.0, r.nodeChecksPerStep), bytesPerGrain,
      args.has("per-node") ? "per_node" : "per_pair", r.coordination,
      args.has("distinct-avatars") ? "distinct" : "shared", r.candidatePairs, r.checkedPairs,
      1e9 * r.secondsPerStep / std::max(1.0, r.checkedPairs));
  return 0;
}

}  // namespace avatar::cli
