// avatar triaxial: a triaxial test of either form (TriaxialRun: isotropic compression to the cell
// pressure, then drained axial loading) with curves.csv, the two curve plots, run.json, VTK
// snapshots, scene .vdb files, checkpoints and stations (grain poses + contacts) for
// `avatar analyze`.
#include "cli_args.h"
#include "verbs.h"

#include "avatar/dem/analysis/csv_table.h"
#include "avatar/dem/analysis/simulation_station.h"
#include "avatar/dem/analysis/triaxial_figures.h"
#include "avatar/dem/dem_output.h"
#include "avatar/dem/scene.h"
#include "avatar/dem/triaxial_checkpoint.h"
#include "avatar/dem/triaxial_config.h"
#include "avatar/dem/triaxial_run.h"
#include "avatar/vdb/atomic_file.h"
#include "avatar/version.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace avatar::cli {
namespace {

// The columns of curves.csv, in order: one table for writing and reading back.
const std::pair<const char*, double TriaxialPoint::*> kCurveColumns[] = {
    {"axial_strain", &TriaxialPoint::axialStrain},
    {"volumetric_strain", &TriaxialPoint::volumetricStrain},
    {"sigma1_Pa", &TriaxialPoint::sigma1_Pa},
    {"sigma3_Pa", &TriaxialPoint::sigma3_Pa},
    {"stress_ratio", &TriaxialPoint::stressRatio},
    {"q_Pa", &TriaxialPoint::q_Pa},
    {"p_Pa", &TriaxialPoint::p_Pa},
    {"porosity", &TriaxialPoint::porosity},
    {"coordination", &TriaxialPoint::coordination},
    {"inertial_number", &TriaxialPoint::inertialNumber},
    {"platen_tilt_rad", &TriaxialPoint::platenTilt_rad},
    {"platen_lateral_m", &TriaxialPoint::platenLateral_m},
    {"contact_axial_Pa", &TriaxialPoint::contactAxial_Pa},
    {"contact_radial_Pa", &TriaxialPoint::contactRadial_Pa},
    {"cell_pressure_Pa", &TriaxialPoint::cellPressure_Pa},
    {"platen_stress_Pa", &TriaxialPoint::platenStress_Pa}};

void writeCurves(const std::string& path, const std::vector<TriaxialPoint>& rows) {
  writeTextAtomically(path, 8, [&](std::ostream& out) {
    const char* separator = "";
    for (const auto& [name, field] : kCurveColumns) {
      out << separator << name;
      separator = ",";
    }
    out << "\n";
    for (const TriaxialPoint& r : rows) {
      separator = "";
      for (const auto& [name, field] : kCurveColumns) {
        out << separator << r.*field;
        separator = ",";
      }
      out << "\n";
    }
  });
}

// curves.csv read back for a resumed run (every column: the resumed file is whole again).
std::vector<TriaxialPoint> readCurves(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  std::vector<TriaxialPoint> rows(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r)
    for (const auto& [name, field] : kCurveColumns) rows[r].*field = t.at(r, t.column(name));
  if (rows.empty()) throwFileError(path, "no rows to resume from");
  return rows;
}

}  // namespace

int runTriaxial(int argc, char** argv) {
  const Args args(argc, argv, 2, {"default", "resume"});
  const bool resume = args.has("resume");
  const auto start = std::chrono::steady_clock::now();
  if (!args.has("default") && args.positional().size() != 1)
    throw UsageError("give a CONFIG file or --default");
  const TriaxialConfig config =
      args.has("default") ? TriaxialConfig() : readTriaxialConfig(args.positional()[0]);
  const std::string dir = args.text("o");
  std::ostringstream used;
  writeTriaxialConfig(used, config);
  std::cerr << "triaxial (" << config.form << " form) with:\n" << used.str();
  TriaxialRun run(config, resume, &std::cerr);
  std::filesystem::create_directories(dir + "/stations");

  std::size_t steps = 0;
  double porosity0 = 0.0, nextOutput = 0.0;
  double nextScene = config.sceneVdbEveryStrain > 0 ? 0.0 : 1e300;
  std::vector<TriaxialPoint> rows;
  if (resume) {
    // The same specimen rebuilt from the config, then the checkpoint's state put on it.
    const TriaxialProgress progress = readTriaxialProgress(dir + "/checkpoint.txt");
    try {
      run.resume(progress, dir + "/checkpoint.bin");
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(dir + "/checkpoint: " + e.what());
    }
    steps = progress.loadingSteps;
    porosity0 = progress.porosity0;
    nextOutput = progress.nextOutput;
    nextScene = progress.nextScene;
    rows = readCurves(dir + "/curves.csv");
    std::cerr << "resumed at loading step " << steps << ", axial strain " << rows.back().axialStrain
              << "\n";
  } else {
    run.compactIsotropically(&std::cerr);
    rows.push_back(run.point());
    porosity0 = rows.back().porosity;
    std::cerr << "isotropic state reached after " << run.isotropicSteps() << " steps, porosity "
              << porosity0 << "\n";
  }
  const MembraneTriaxial* membrane = run.membrane();
  const Simulation& sim = run.simulation();
  // Checkpoint: the simulation's state and where the run stands, written whole each time.
  auto checkpoint = [&] {
    TriaxialProgress p = run.progress();
    p.loadingSteps = steps;
    p.porosity0 = porosity0;
    p.nextOutput = nextOutput;
    p.nextScene = nextScene;
    sim.saveCheckpoint(dir + "/checkpoint.bin");
    writeTriaxialProgress(dir + "/checkpoint.txt", p);
  };
  GrainVtkWriter vtk;
  const double sceneVoxel = config.sceneVoxel_m > 0 ? config.sceneVoxel_m : config.d50_m / 8;
  bool warned = false;
  while (rows.back().axialStrain < config.axialStrain) {
    run.stepAxial();
    if (++steps % 50 != 0) continue;
    rows.push_back(run.point());
    const TriaxialPoint& r = rows.back();
    if (r.inertialNumber > 1e-3 && !warned) {
      std::cerr << "warning: inertial number " << r.inertialNumber
                << " > 1e-3: not quasi-static; lower axial_strain_rate_1_s\n";
      warned = true;
    }
    if (r.axialStrain >= nextScene) {
      // The grains as one level set other VDB tools open, named by strain in permille.
      char name[64];
      std::snprintf(name, sizeof(name), "/scene_%04d.vdb", int(std::lround(r.axialStrain * 1000)));
      writeSceneVdb(dir + name, placedGrains(sim), sceneVoxel);
      nextScene += config.sceneVdbEveryStrain;
    }
    if (r.axialStrain >= nextOutput) {
      char name[64];
      std::snprintf(name, sizeof(name), "/grains_%04d.vtk", int(std::lround(r.axialStrain * 1000)));
      vtk.write(dir + name, sim);
      const std::string tag = std::string(name).substr(8, 4);
      writeContactsVtk(dir + "/contacts_" + tag + ".vtk", sim);
      if (membrane) {
        writeMembraneVtk(dir + "/membrane_" + tag + ".vtk", membrane->membrane(), sim);
        writePlatensVtk(dir + "/platens_" + tag + ".vtk", sim,
                        membrane->platen().options().radius_m);
      }
      // Stations for `avatar analyze`: grain poses and contacts at this axial strain.
      const Station station = stationOf(sim);
      writeStation(dir + "/stations/station_" + tag + ".csv", station,
                   {{"axial_strain", r.axialStrain}});
      writeContacts(dir + "/stations/contacts_" + tag + ".csv", station.contacts);
      writeCurves(dir + "/curves.csv", rows);
      writeTriaxialCurvePlots(dir, rows, "triaxial test, " + config.form + " form");
      nextOutput += config.outputEveryStrain;
      checkpoint();
      std::cerr << "axial strain " << r.axialStrain << "  stress ratio " << r.stressRatio
                << "  volumetric strain " << r.volumetricStrain << "  sigma3 " << r.sigma3_Pa
                << " Pa\n";
    }
  }
  writeCurves(dir + "/curves.csv", rows);
  writeTriaxialCurvePlots(dir, rows, "triaxial test, " + config.form + " form");
  // The membrane's final radius profile (bulging), as `avatar diagnose --radius-profile` reads
  // a measured one.
  if (membrane)
    writeTextAtomically(dir + "/radius_profile.csv", 9, [&](std::ostream& out) {
      out << "height_m,radius_m\n";
      for (const Eigen::Vector2d& ring : membrane->membrane().radiusProfile_m(sim.bodies()))
        out << ring.x() << "," << ring.y() << "\n";
    });
  checkpoint();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t peak = 0;
  for (std::size_t n = 0; n < rows.size(); ++n)
    if (rows[n].stressRatio > rows[peak].stressRatio) peak = n;
  writeTextAtomically(dir + "/run.json", 9, [&](std::ostream& out) {
    out << "{\n  \"software\": \"avatar " << version() << "\",\n";
    std::istringstream lines(used.str());
    std::string line;
    while (std::getline(lines, line)) {
      const std::size_t eq = line.find(" = ");
      const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
      const bool text = key == "shape" || key == "form";
      out << "  \"" << key << "\": " << (text ? "\"" + value + "\"" : value) << ",\n";
    }
    out << "  \"time_step_s\": " << sim.options().timeStep_s
        << ",\n  \"isotropic_steps\": " << run.isotropicSteps()
        << ",\n  \"loading_steps\": " << steps << ",\n  \"porosity_after_isotropic\": " << porosity0
        << ",\n  \"compaction_friction_used\": " << run.compactionFriction()
        << ",\n  \"mass_scaling\": \"none\",\n  \"membrane_spheres\": "
        << (membrane ? membrane->membrane().spheres() : 0) << ",\n  \"wall_time_s\": " << wall
        << "\n}\n";
  });
  if (membrane && membrane->escapedGrains() > 0)
    std::cerr << "warning: " << membrane->escapedGrains() << " grains escaped the membrane\n";
  std::printf(
      "TRIAXIAL form=%s grains=%zu porosity0=%.4f peak_stress_ratio=%.3f at_axial_strain=%.4f "
      "final_volumetric_strain=%.5f wall_s=%.1f\n",
      config.form.c_str(), run.rigid().constants().grains, porosity0, rows[peak].stressRatio,
      rows[peak].axialStrain, rows.back().volumetricStrain, wall);
  return 0;
}

}  // namespace avatar::cli
