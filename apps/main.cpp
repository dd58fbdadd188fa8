// avatar: command-line front end of the avatar library. `avatar help` lists the verbs.
#include "cli_args.h"
#include "verbs.h"

#include "avatar/version.h"

#include <cstring>
#include <iostream>

namespace {

void usage(std::ostream& out) {
  out << "avatar " << avatar::version() << " - level-set avatars of grains\n"
      << "usage: avatar <verb> [flags]\n"
      << "  demo  [-o DIR]                      build a few avatars, write .vdb files, print "
         "properties\n"
      << "  build SHAPE --voxel-size M [--density KG_M3] [--node-spacing VOX] [--seed N] -o OUT\n"
      << "        SHAPE: --sphere D_VOX | --ellipsoid A B C (semi-axes, voxels)\n"
      << "               | --superquadric A B C E1 E2 | --mesh FILE.stl|obj [--mesh-unit-m M]\n"
      << "               | --morphology FILE.txt\n"
      << "        OUT: .vdb (avatar file) or .txt (morphology text format)\n"
      << "  info  FILE.vdb|FILE.txt [--voxel-size M --density KG_M3]   print an avatar's "
         "properties\n"
      << "  sand  TABLE.csv --voxel-size M [--count N] [--diameter D_VOX] [--seed N] -o DIR\n"
      << "        sand-like grains matching a Sand Atlas table's median shape statistics\n"
      << "  deposit [--grains N] [--shape irregular|sphere] [--diameter M] [--voxels-per-diameter "
         "V]\n"
      << "        [--kn N_M] [--ks N_M] [--mu MU] [--mode per-node|per-pair] [--steps N] [--dt S]\n"
      << "        [--output-every N] [--checkpoint-every N] [--resume FILE] [--scene-vdb VOXEL_M] "
         "-o DIR\n"
      << "        grains falling into a box: timeseries.csv, grains_*.vtk, contacts_*.vtk, "
         "checkpoint.bin,\n"
      << "        final_state.txt + avatars/*.txt, scene.vdb\n"
      << "  triaxial CONFIG -o DIR | triaxial --default -o DIR\n"
      << "        rigid-form triaxial test (isotropic, then axial loading): curves.csv, run.json,\n"
      << "        grains_*.vtk; CONFIG is 'key = value' lines (the defaults are printed)\n"
      << "  step-bench --generate N --cells C [--shape superellipsoid|irregular] [--shapes K]\n"
      << "        [--nodes N] [--pressure PA] [--seed N] -o DIR\n"
      << "        a dense periodic packing at rest (morphology files + state file)\n"
      << "  step-bench --avatars DIR --state FILE --voxel-size M [--steps N] [--threads T]\n"
      << "        [--kn N_M] [--ks N_M] [--mu MU] [--dt S] [--per-node] [--distinct-avatars]\n"
      << "        [--membrane-specimen GRAINS [--membrane-spheres N]] [--level-set-spheres]\n"
      << "        seconds per step on that assembly: one BENCH line\n"
      << "  analyze STATION0 STATION1 [...] [--tracking] [--d50 M] [--volume M3] [--axis z]\n"
      << "        [--sigmas 2] [--band-thickness D50S] [--labels L0,L1,...] [--no-figures]\n"
      << "        [--band-point X Y Z --band-normal NX NY NZ] -o DIR\n"
      << "        rotations, local strain, shear band, contact stress and fabric per station pair\n"
      << "        (stations: id,x_m,y_m,z_m,qw,qx,qy,qz CSV or DEM state files; contacts_X.csv\n"
      << "        beside station_X.csv is used; --tracking: files after the first are tracking\n"
      << "        tables relative to it): bands.csv, pair_*/{grains,profile,stress,rose}.csv, "
         "PNGs\n"
      << "  diagnose --measured FILE FILE... [--calibrate T1,T2] [--candidates hertz,...]\n"
      << "        [--grains 100] [--cylinder-grains 300] [--realisations 2]\n"
      << "        [--evaluations-per-parameter 15] [--profiled-parameters 1] "
         "[--max-axial-strain 0.15]\n"
      << "        [--d50 M]"
         " [--porosity-tolerance 0.003] [--pressure-group 0.1] [--void-ratio-range "
         "EMIN,EMAX]\n"
      << "        [--shape sphere|irregular | --sand-atlas TABLE.csv | --avatars DIR]\n"
      << "        [--distinct-grains 4 (16 with --sand-atlas)] [--max-isotropic-steps 100000]\n"
      << "        [--contact-mode per-pair|per-node (per-node with --sand-atlas, --avatars)]\n"
      << "        [--radius-profile T1=FILE,...] [--kinematics T1=FILE,...] -o DIR\n"
      << "        what LS-DEM gets wrong against measured tests (KFSDB .dat or CSV), the cause\n"
      << "        among the model extensions and its gain: report.json, summary.txt, PNGs\n"
      << "  image SCAN [--voxel-size M] [--denoise VOX] [--edge-blur VOX] [--density KG_M3]\n"
      << "        [--evolution edge|region] [--image-grain-intensity] -o DIR\n"
      << "        XRCT volume (.tif/.tiff, folder of slices, or raw .hdr) to one avatar per "
         "grain:\n"
      << "        final_state.txt + avatars/grain_ID.vdb, grains.csv, contacts.csv, scene.vdb\n"
      << "  scan SPECIMEN --voxel-size M [--psf VOX] [--noise F] [--seed N] [--type "
         "uint8|uint16|float32]\n"
      << "        [--margin VOX] [--avatar-voxel-size M] -o VOLUME.tif|.hdr\n"
      << "        synthetic XRCT of a specimen folder (final_state.txt + avatars/)\n"
      << "  track STATION_A STATION_B [--voxel-size M] [--max-displacement M] -o DIR\n"
      << "        grain kinematics between two scans: kinematics.csv, grains_a/b.csv, "
         "contacts_a/b.csv\n"
      << "  version                             print the version\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help")) {
    usage(std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  try {
    if (verb == "version") {
      std::cout << avatar::version() << "\n";
      return 0;
    }
    if (verb == "demo") return avatar::cli::runDemo(argc, argv);
    if (verb == "build") return avatar::cli::runBuild(argc, argv);
    if (verb == "info") return avatar::cli::runInfo(argc, argv);
    if (verb == "sand") return avatar::cli::runSand(argc, argv);
    if (verb == "step-bench") return avatar::cli::runStepBench(argc, argv);
    if (verb == "deposit") return avatar::cli::runDeposit(argc, argv);
    if (verb == "triaxial") return avatar::cli::runTriaxial(argc, argv);
    if (verb == "analyze") return avatar::cli::runAnalyze(argc, argv);
    if (verb == "diagnose") return avatar::cli::runDiagnose(argc, argv);
    if (verb == "image") return avatar::cli::runImage(argc, argv);
    if (verb == "scan") return avatar::cli::runScan(argc, argv);
    if (verb == "track") return avatar::cli::runTrack(argc, argv);
    std::cerr << "avatar: unknown verb '" << verb << "'\n";
    usage(std::cerr);
    return 2;
  } catch (const avatar::cli::UsageError& e) {
    std::cerr << "avatar " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "avatar " << verb << ": error: " << e.what() << "\n";
    return 1;
  }
}
