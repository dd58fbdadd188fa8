// The verbs of the avatar command line; each returns the process exit status.
#pragma once

namespace avatar::cli {

int runDemo(int argc, char** argv);
int runBuild(int argc, char** argv);
int runInfo(int argc, char** argv);
int runSand(int argc, char** argv);
int runStepBench(int argc, char** argv);
int runDeposit(int argc, char** argv);
int runTriaxial(int argc, char** argv);
int runAnalyze(int argc, char** argv);
int runDiagnose(int argc, char** argv);
int runImage(int argc, char** argv);
int runScan(int argc, char** argv);
int runTrack(int argc, char** argv);

}  // namespace avatar::cli
