// The registry of model extensions a diagnosis tries (issue: model discrepancy): the baseline
// (linear contact, Coulomb friction) and one mechanism added to it at a time, each with the
// parameters a calibration sets and the signature it leaves on the curve features, so a
// discrepancy can be matched to a cause. New mechanisms are one entry here.
#pragma once

#include "avatar/dem/contact_model.h"
#include "avatar/dem/diagnose/bayesian_optimiser.h"

#include <functional>
#include <string>
#include <vector>

namespace avatar {

/// What a simulated test runs with: the grain contact law and the boundary form.
struct ModelSettings {
  ContactParameters contact;
  std::string form = "periodic";  ///< periodic | rigid | membrane
  bool platenTilts = false;       ///< membrane form: the loading platen may tilt
  /// The grains: empty, the simulator's own (DemSimulatorOptions::shape); otherwise sphere or
  /// irregular, which a simulator of another shape runs with avatars of that shape.
  std::string shape;
};

struct ModelParameter {
  std::string name;  ///< with its unit, as in the config files (friction has none)
  double lower = 0.0, upper = 1.0;
  bool logScale = false;
};

struct Mechanism {
  /// baseline | hertz | rolling_resistance | membrane | platen_rotation | particle_shape
  std::string id;
  std::string description;  ///< the mechanism in a line
  std::string signature;    ///< what it changes in the features, for the report
  std::vector<ModelParameter> parameters;  ///< everything calibrated, the baseline's included
  std::function<ModelSettings(const std::vector<double>&)> settings;
  bool needsCylinder = false;  ///< boundary mechanisms: not in a periodic cell
};

/// The registry; [0] is the baseline.
const std::vector<Mechanism>& modelRegistry();
/// Throws naming the unknown id and listing the known ones.
const Mechanism& findModel(const std::string& id);
/// The calibration box of a model's parameters.
ParameterBox parameterBox(const Mechanism& model);
/// Parameters beyond the baseline's (the penalty a significance test charges).
std::size_t extraParameters(const Mechanism& model);

}  // namespace avatar
