// avatar-bench SUITE: benchmark programs that print machine-readable `BENCH` lines.
// Suites: vdb (avatar memory, sampling speed, accuracy, mass properties); analysis [GRAINS]
// (one station pair of a 53,939-grain specimen, from files to figures); imaging-accuracy,
// imaging-segmentation, imaging-pipeline, imaging-contacts (LS-imaging: see imaging_bench.cpp);
// diagnose-hidden (the hidden-mechanism diagnosis on LS-DEM runs: diagnose_hidden_bench.cpp);
// diagnose-signatures (the boundary forms' features against the periodic cell's); diagnose-probe
// (one parameter set on measured tests with a diagnosis's packings).
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace avatar::bench {
void runVdbSuite();
void runAnalysisSuite(std::size_t grains);
void runImagingAccuracy(int trials, std::string only, double onlyDiameter_vox, double onlyNoise,
                        int firstTrial);
void runImagingSegmentation(std::size_t grains, double brightnessSpread,
                            const std::vector<std::string>& flags);
void runImagingPipeline(std::size_t grains, int size);
void runImagingContacts(int across);
void runDiagnoseHidden(const std::string& mechanism, std::size_t grains,
                       std::size_t evaluationsPerParameter, std::size_t realisations,
                       double maxAxialStrain, std::size_t measuredRealisations, std::string out,
                       bool observations);
void runDiagnoseSignatures(double porosity, double cellPressure_Pa, int seeds);
void runDiagnoseProbe(const std::string& dir, const std::string& voidRatios, double maxAxialStrain,
                      const std::string& parameters, const std::vector<std::string>& files);
void runDiagnosePacking(const std::string& shape, std::size_t grains, std::size_t maxSteps,
                        const std::vector<std::string>& extra);
}  // namespace avatar::bench

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "vdb") == 0) {
    avatar::bench::runVdbSuite();
    return 0;
  }
  if ((argc == 2 || argc == 3) && std::strcmp(argv[1], "analysis") == 0) {
    avatar::bench::runAnalysisSuite(argc == 3 ? std::strtoul(argv[2], nullptr, 10) : 53939);
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "imaging-accuracy") == 0) {
    avatar::bench::runImagingAccuracy(argc >= 3 ? std::atoi(argv[2]) : 20, argc >= 4 ? argv[3] : "",
                                      argc >= 5 ? std::atof(argv[4]) : 0.0,
                                      argc >= 6 ? std::atof(argv[5]) : -1.0,
                                      argc >= 7 ? std::atoi(argv[6]) : 0);
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "imaging-segmentation") == 0) {
    avatar::bench::runImagingSegmentation(
        argc >= 3 ? std::strtoul(argv[2], nullptr, 10) : 500, argc >= 4 ? std::atof(argv[3]) : 0.0,
        std::vector<std::string>(argv + std::min(argc, 4), argv + argc));
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "imaging-pipeline") == 0) {
    avatar::bench::runImagingPipeline(argc >= 3 ? std::strtoul(argv[2], nullptr, 10) : 3000,
                                      argc >= 4 ? std::atoi(argv[3]) : 512);
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "imaging-contacts") == 0) {
    avatar::bench::runImagingContacts(argc >= 3 ? std::atoi(argv[2]) : 5);
    return 0;
  }
  if (argc >= 3 && std::strcmp(argv[1], "diagnose-hidden") == 0) {
    try {
      avatar::bench::runDiagnoseHidden(
          argv[2], argc >= 4 ? std::strtoul(argv[3], nullptr, 10) : 100,
          argc >= 5 ? std::strtoul(argv[4], nullptr, 10) : 6,
          argc >= 6 ? std::strtoul(argv[5], nullptr, 10) : 2, argc >= 7 ? std::atof(argv[6]) : 0.08,
          argc >= 8 ? std::strtoul(argv[7], nullptr, 10) : 3, argc >= 9 ? argv[8] : "",
          !(argc >= 10 && std::strcmp(argv[9], "curves") == 0));
    } catch (const std::exception& e) {  // a bad mechanism, a checkpoint of other options
      std::cerr << "avatar-bench diagnose-hidden: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "diagnose-signatures") == 0) {
    avatar::bench::runDiagnoseSignatures(argc >= 3 ? std::atof(argv[2]) : 0.40,
                                         argc >= 4 ? std::atof(argv[3]) : 1e5,
                                         argc >= 5 ? std::atoi(argv[4]) : 2);
    return 0;
  }
  if (argc >= 7 && std::strcmp(argv[1], "diagnose-probe") == 0) {
    try {
      avatar::bench::runDiagnoseProbe(argv[2], argv[3], std::atof(argv[4]), argv[5],
                                      std::vector<std::string>(argv + 6, argv + argc));
    } catch (const std::exception& e) {  // a bad number, a checkpoint of other options, a file
      std::cerr << "avatar-bench diagnose-probe: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (argc >= 5 && std::strcmp(argv[1], "diagnose-packing") == 0) {
    try {
      avatar::bench::runDiagnosePacking(argv[2], std::strtoul(argv[3], nullptr, 10),
                                        std::strtoul(argv[4], nullptr, 10),
                                        std::vector<std::string>(argv + 5, argv + argc));
    } catch (const std::exception& e) {  // a bad shape, a table or folder it cannot read
      std::cerr << "avatar-bench diagnose-packing: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  std::cerr
      << "usage: avatar-bench vdb | analysis [GRAINS] | imaging-accuracy [TRIALS] "
         "[all|tracking|tracking-distance|contacts|bound]\n"
         "         [DIAMETER_VOX] [NOISE] [FIRST_TRIAL]\n"
         "       | imaging-segmentation [GRAINS] [SPREAD] [gac|region] [global-intensity] "
         "[blur=VOXELS]\n"
         "       | imaging-pipeline [GRAINS] [SIZE] | imaging-contacts [ACROSS]\n"
         "       | diagnose-hidden baseline|hertz|rolling_resistance|membrane|platen_rotation "
         "[GRAINS] [EVALUATIONS_PER_PARAMETER]\n"
         "         [REALISATIONS] [MAX_AXIAL_STRAIN] [MEASURED_REALISATIONS] [OUT] [curves]\n"
         "       | diagnose-signatures [POROSITY] [CELL_PRESSURE_Pa] [SEEDS]\n"
         "       | diagnose-probe DIAGNOSIS_DIR EMIN,EMAX|- MAX_AXIAL_STRAIN KN,MU,MU_R\n"
         "         [sand-atlas=TABLE] [grains=N] [max-isotropic-steps=N] FILE...\n"
         "       | diagnose-packing sphere|irregular|sand|given GRAINS MAX_STEPS "
         "[TABLE|AVATAR_DIR]\n"
         "         [per-pair|per-node] [strain=AXIAL_STRAIN] [friction=COMPACTION_FRICTION]\n"
         "         [step=FRACTION_OF_THE_CRITICAL_STEP]\n";
  return 2;
}
