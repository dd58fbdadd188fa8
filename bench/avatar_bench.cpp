// avatar-bench SUITE: benchmark programs that print machine-readable `BENCH` lines.
// Suites: vdb (avatar memory, sampling speed, accuracy, mass properties).
#include <cstring>
#include <iostream>

namespace avatar::bench {
void runVdbSuite();
}

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "vdb") != 0) {
    std::cerr << "usage: avatar-bench vdb\n";
    return 2;
  }
  avatar::bench::runVdbSuite();
  return 0;
}
