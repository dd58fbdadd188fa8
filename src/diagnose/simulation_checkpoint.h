// A diagnosis checkpoint: every simulation's curves appended to a text file as soon as it
// finishes, so that a diagnosis killed after hours and started again with the same inputs replays
// what it already has instead of simulating it again. The diagnosis is deterministic given its
// simulations (the optimiser is seeded), so the replayed run takes the same path and gives the
// same report as an uninterrupted one.
//
// File format (text, one record per line, numbers as hexadecimal floats so they round-trip
// exactly):
//   # avatar diagnosis checkpoint 1
//   options <one line describing the inputs; a checkpoint is refused for other inputs>
//   state <key> <count> <values...>        simulator state that later runs depend on
//   sim <key> <points> <axial strain...> <volumetric strain...> <stress ratio...> <q...> <p...>
//       [tilt <platen tilt...>] [profile <m> <heights...> <radii...>] [rotation <m> <angles...>]
//       (the observations, where the run has them)
//   fail <key> <message>                   a run that threw std::runtime_error: replayed as such
// A last line cut short by a kill is dropped (and the file truncated to the last whole record).
#pragma once

#include "avatar/dem/diagnose/diagnosis.h"

#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace avatar {

/// A double as a C hexadecimal float (reads back to the same bits), and back: false unless the
/// whole text is a number. The checkpoint's records and the simulator state keys use both.
std::string exactText(double x);
bool parseExact(const std::string& text, double& x);

class SimulationCheckpoint {
 public:
  /// Opens `path`, replaying what it holds (the file is created with the first record). Throws
  /// std::runtime_error naming the file, the line and the fix for a file written for other
  /// `options` or a corrupt record.
  SimulationCheckpoint(std::string path, const std::string& options);

  /// `simulate` behind the checkpoint: a recorded simulation is returned from the file, a new one
  /// is run, then appended (and `afterRun` called, to record simulator state with putState). A run
  /// that throws std::runtime_error (a failed simulation) is recorded too and throws the same
  /// message when replayed; other exceptions (a kill, a mechanism the simulator cannot run) are
  /// not recorded.
  TestSimulator wrap(TestSimulator simulate, std::function<void()> afterRun = {});

  /// Simulator state that later simulations depend on (e.g. a porosity-friction curve), kept by
  /// key; putState appends a record when the values are new or changed.
  void putState(const std::string& key, const std::vector<double>& values);
  const std::map<std::string, std::vector<double>>& state() const { return state_; }

  const std::string& path() const { return path_; }
  std::size_t recorded() const { return simulations_.size(); }  ///< curves in the file
  std::size_t recordedFailures() const { return failures_.size(); }
  std::size_t replayed() const { return replayed_; }            ///< returned from the file
  bool droppedPartialLine() const { return droppedPartialLine_; }

  /// The record key of one simulation: every input that changes its result.
  static std::string key(const ModelSettings& model, const TestCondition& test, uint32_t seed);

 private:
  void load(const std::string& options);
  void append(const std::string& line);
  std::string path_, options_;
  std::map<std::string, TriaxialCurves> simulations_;
  std::map<std::string, std::string> failures_;  ///< key -> the failed run's message
  std::map<std::string, std::vector<double>> state_;
  std::size_t replayed_ = 0;
  bool droppedPartialLine_ = false;
  std::mutex mutex_;
};

}  // namespace avatar
