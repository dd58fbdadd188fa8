#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ios>
#include <sstream>
#include <stdexcept>

namespace avatar {
namespace {

const char* const kHeader = "# avatar diagnosis checkpoint 1";

/// Whitespace would split a record's tokens: test ids are file stems and may hold spaces.
std::string token(const std::string& text) {
  std::string out;
  for (char c : text)
    out += (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '%') ? '_' : c;
  return out;
}

std::string oneLine(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

}  // namespace

std::string exactText(double x) {
  std::ostringstream s;
  s << std::hexfloat << x;
  return s.str();
}

bool parseExact(const std::string& text, double& x) {
  char* stop = nullptr;
  x = std::strtod(text.c_str(), &stop);
  return stop != text.c_str() && *stop == '\0';
}

std::string SimulationCheckpoint::key(const ModelSettings& m, const TestCondition& t,
                                      uint32_t seed) {
  const ContactParameters& c = m.contact;
  std::ostringstream k;
  k << "form=" << token(m.form) << ";tilt=" << int(m.platenTilts)
    << ";normal=" << token(c.normalLaw) << ";tangential=" << token(c.tangentialLaw)
    << ";kn=" << exactText(c.normalStiffness_N_m) << ";E=" << exactText(c.youngModulus_Pa)
    << ";nu=" << exactText(c.poissonRatio) << ";kt=" << exactText(c.shearStiffness_N_m)
    << ";mu=" << exactText(c.friction) << ";e=" << exactText(c.restitution)
    << ";mur=" << exactText(c.rollingFriction) << ";test=" << token(t.id)
    << ";n0=" << exactText(t.porosity0) << ";p=" << exactText(t.cellPressure_Pa)
    << ";eps=" << exactText(t.maxAxialStrain) << ";seed=" << seed;
  // Added with the particle_shape mechanism: keys of the simulator's own grains are as before.
  if (!m.shape.empty()) k << ";shape=" << token(m.shape);
  // A candidate's grains other than spheres step at their turning radius's critical step (from
  // 2026-12-21, as describe(DemSimulatorOptions) says for the simulator's own): its records of
  // before are other runs.
  if (!m.shape.empty() && m.shape != "sphere") k << ";step=turning_radius";
  // Cylinders packed to their test's density on their own porosity curve, their sizes shuffled
  // over the lattice sites by the seed (DemSimulator, rigid_triaxial.cpp, from 2026-12-21): the
  // cylinder records of before (";cylinder=matched", and none) are other runs. Periodic records
  // keep their keys.
  if (m.form != "periodic") k << ";cylinder=shuffled";
  return k.str();
}

SimulationCheckpoint::SimulationCheckpoint(std::string path, const std::string& options)
    : path_(std::move(path)) {
  load(oneLine(options));
}

void SimulationCheckpoint::load(const std::string& options) {
  options_ = options;
  if (!std::filesystem::exists(path_)) return;  // written with the first record
  std::ifstream in(path_, std::ios::binary);
  if (!in) throwFileError(path_, "cannot read the diagnosis checkpoint");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  auto corrupt = [&](std::size_t line, const std::string& what) {
    throwFileError(path_, "line " + std::to_string(line) + ": " + what +
                              "; delete the checkpoint to start the diagnosis afresh");
  };
  std::size_t begin = 0, lineNo = 0, goodBytes = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {  // cut short by a kill: the newline is written last
      droppedPartialLine_ = true;
      break;
    }
    const std::string line = text.substr(begin, end - begin);
    ++lineNo;
    begin = end + 1;
    if (lineNo == 1) {
      if (line != kHeader)
        corrupt(1, "not a diagnosis checkpoint (expected \"" + std::string(kHeader) + "\")");
    } else if (lineNo == 2) {
      if (line.rfind("options ", 0) != 0) corrupt(2, "no options line");
      if (line.substr(8) != options)
        throwFileError(path_, "written by a diagnosis of other inputs (was: " + line.substr(8) +
                                  "; now: " + options +
                                  "): write to another -o folder, or delete the checkpoint");
    } else {
      const std::vector<std::string> t = tokens(line);
      auto number = [&](std::size_t i) {
        if (i >= t.size()) corrupt(lineNo, "too few values");
        double x = 0.0;
        if (!parseExact(t[i], x)) corrupt(lineNo, "\"" + t[i] + "\" is not a number");
        return x;
      };
      auto count = [&](std::size_t i, std::size_t limit) {
        const double n = number(i);
        if (!(n >= 0 && n <= double(limit) && n == std::floor(n))) corrupt(lineNo, "bad count");
        return std::size_t(n);
      };
      if (t.size() < 3) corrupt(lineNo, "a record needs a kind, a key and a count");
      if (t[0] == "state") {
        const std::size_t n = count(2, t.size());
        if (t.size() != 3 + n) corrupt(lineNo, "expected " + std::to_string(n) + " values");
        std::vector<double> v;
        for (std::size_t i = 0; i < n; ++i) v.push_back(number(3 + i));
        state_[t[1]] = v;
      } else if (t[0] == "sim") {
        const std::size_t n = count(2, t.size());
        if (t.size() < 3 + 5 * n) corrupt(lineNo, "expected 5 x " + std::to_string(n) + " values");
        TriaxialCurves c;
        std::vector<double>* columns[5] = {&c.axialStrain, &c.volumetricStrain, &c.stressRatio,
                                           &c.q_Pa, &c.p_Pa};
        for (std::size_t a = 0; a < 5; ++a)
          for (std::size_t i = 0; i < n; ++i) columns[a]->push_back(number(3 + a * n + i));
        // The observations after the curves, each tagged: "tilt" and n values, "profile", m,
        // m heights and m radii, "rotation", m and m grain rotations.
        for (std::size_t at = 3 + 5 * n; at < t.size();) {
          if (t[at] == "tilt") {
            if (t.size() < at + 1 + n)
              corrupt(lineNo, "a tilt needs " + std::to_string(n) + " values");
            for (std::size_t i = 0; i < n; ++i) c.platenTilt_rad.push_back(number(at + 1 + i));
            at += 1 + n;
          } else if (t[at] == "profile") {
            const std::size_t m = count(at + 1, t.size());
            if (t.size() < at + 2 + 2 * m)
              corrupt(lineNo, "a profile needs 2 x " + std::to_string(m) + " values");
            for (std::size_t i = 0; i < m; ++i) {
              c.finalRadius.height_m.push_back(number(at + 2 + i));
              c.finalRadius.radius_m.push_back(number(at + 2 + m + i));
            }
            at += 2 + 2 * m;
          } else if (t[at] == "rotation") {
            const std::size_t m = count(at + 1, t.size());
            if (t.size() < at + 2 + m)
              corrupt(lineNo, "a rotation needs " + std::to_string(m) + " values");
            for (std::size_t i = 0; i < m; ++i) c.grainRotation_rad.push_back(number(at + 2 + i));
            at += 2 + m;
          } else {
            corrupt(lineNo, "unknown observation \"" + t[at] + "\" after the curves");
          }
        }
        simulations_[t[1]] = c;
      } else if (t[0] == "fail") {
        // The message is the rest of the line (one line, see wrap()).
        const std::size_t start = line.find(t[1]) + t[1].size() + 1;
        failures_[t[1]] = line.substr(std::min(start, line.size()));
      } else {
        corrupt(lineNo, "unknown record \"" + t[0] + "\"");
      }
    }
    goodBytes = begin;
  }
  if (lineNo < 2) throwFileError(path_, "no header: not a diagnosis checkpoint; delete it");
  if (droppedPartialLine_) std::filesystem::resize_file(path_, goodBytes);
}

void SimulationCheckpoint::append(const std::string& line) {
  if (!std::filesystem::exists(path_)) {
    const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    writeTextAtomically(
        path_, 6, [&](std::ostream& out) { out << kHeader << "\noptions " << options_ << "\n"; });
  }
  std::ofstream out(path_, std::ios::app | std::ios::binary);
  out << line << '\n';
  out.flush();
  if (!out) throwFileError(path_, "cannot append to the diagnosis checkpoint (disk full?)");
}

void SimulationCheckpoint::putState(const std::string& key, const std::vector<double>& values) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto known = state_.find(token(key));
  if (known != state_.end() && known->second == values) return;
  state_[token(key)] = values;
  std::string line = "state " + token(key) + " " + std::to_string(values.size());
  for (double v : values) line += " " + exactText(v);
  append(line);
}

TestSimulator SimulationCheckpoint::wrap(TestSimulator simulate, std::function<void()> afterRun) {
  return [this, simulate = std::move(simulate), afterRun = std::move(afterRun)](
             const ModelSettings& m, const TestCondition& t, uint32_t seed) {
    const std::string k = key(m, t, seed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto known = simulations_.find(k);
      if (known != simulations_.end()) {
        ++replayed_;
        return known->second;
      }
      const auto failed = failures_.find(k);
      if (failed != failures_.end()) {  // a run that failed fails again, without the hours
        ++replayed_;
        throw std::runtime_error(failed->second);
      }
    }
    TriaxialCurves c;
    try {
      c = simulate(m, t, seed);
    } catch (const std::runtime_error& failure) {  // a failed run (the diagnosis scores it)
      std::lock_guard<std::mutex> lock(mutex_);
      const std::string message = failure.what()[0] ? oneLine(failure.what()) : "failed";
      append("fail " + k + " " + message);
      failures_[k] = message;
      throw;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::string line = "sim " + k + " " + std::to_string(c.size());
      for (const std::vector<double>* column :
           {&c.axialStrain, &c.volumetricStrain, &c.stressRatio, &c.q_Pa, &c.p_Pa}) {
        if (column->size() != c.size())
          throw std::logic_error("checkpoint: a simulation's curves have unequal lengths");
        for (double v : *column) line += " " + exactText(v);
      }
      // A platen that never tilted is not written (replayed without a tilt: the same, none).
      if (std::any_of(c.platenTilt_rad.begin(), c.platenTilt_rad.end(),
                      [](double a) { return a != 0.0; })) {
        if (c.platenTilt_rad.size() != c.size())
          throw std::logic_error("checkpoint: a simulation's tilt and curves have unequal lengths");
        line += " tilt";
        for (double v : c.platenTilt_rad) line += " " + exactText(v);
      }
      if (c.finalRadius.size() > 0) {
        line += " profile " + std::to_string(c.finalRadius.size());
        for (const std::vector<double>* column : {&c.finalRadius.height_m, &c.finalRadius.radius_m})
          for (double v : *column) line += " " + exactText(v);
      }
      if (!c.grainRotation_rad.empty()) {
        line += " rotation " + std::to_string(c.grainRotation_rad.size());
        for (double v : c.grainRotation_rad) line += " " + exactText(v);
      }
      append(line);
      simulations_[k] = c;
    }
    if (afterRun) afterRun();
    return c;
  };
}

}  // namespace avatar
