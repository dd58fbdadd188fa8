// avatar-bench SUITE: benchmark programs that print machine-readable `BENCH` lines.
// Suites: vdb (avatar memory, sampling speed, accuracy, mass properties); analysis [GRAINS]
// (one station pair of a 53,939-grain specimen, from files to figures).
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace avatar::bench {
void runVdbSuite();
void runAnalysisSuite(std::size_t grains);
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
  std::cerr << "usage: avatar-bench vdb | avatar-bench analysis [GRAINS]\n";
  return 2;
}
