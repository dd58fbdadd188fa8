#include "avatar/dem/diagnose/mechanisms.h"

#include <stdexcept>

namespace avatar {
namespace {

// The baseline's two: a linear normal stiffness (shear stiffness tied at 0.7 of it, the usual
// ratio for elastic contacts) and the Coulomb friction coefficient.
const ModelParameter kStiffness{"normal_stiffness_N_m", 2e3, 2e5, true};
const ModelParameter kFriction{"friction", 0.1, 1.0, false};

ContactParameters linear(double stiffness, double friction) {
  ContactParameters c;
  c.normalLaw = "linear";
  c.normalStiffness_N_m = stiffness;
  c.shearStiffness_N_m = 0.7 * stiffness;
  c.friction = friction;
  return c;
}

}  // namespace

const std::vector<Mechanism>& modelRegistry() {
  static const std::vector<Mechanism> models = [] {
    std::vector<Mechanism> m;
    m.push_back({"baseline",
                 "linear normal spring, Coulomb friction with shear history",
                 "",
                 {kStiffness, kFriction},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(p[0], p[1]);
                   return s;
                 }});
    m.push_back({"hertz",
                 "Hertzian contact: stiffness grows with the overlap (and the pressure)",
                 "initial stiffness grows with pressure as p^(1/3); the baseline's is flat",
                 {{"young_modulus_Pa", 1e8, 1e11, true}, kFriction},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(1e4, p[1]);
                   s.contact.normalLaw = "hertz";
                   s.contact.youngModulus_Pa = p[0];
                   return s;
                 }});
    m.push_back({"rolling_resistance",
                 "rolling resistance mu_r R* F_n: the angularity and roughness the avatars miss",
                 "higher peak stress ratio and dilatancy rate, most on dense tests",
                 {kStiffness, kFriction, {"rolling_friction", 0.0, 0.3, false}},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(p[0], p[1]);
                   s.contact.rollingFriction = p[2];
                   return s;
                 }});
    m.push_back({"membrane",
                 "flexible membrane instead of rigid walls (platen kept level)",
                 "lower peak and softer post-peak with bulging, lower volumetric dilation",
                 {kStiffness, kFriction},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(p[0], p[1]);
                   s.form = "membrane";
                   return s;
                 },
                 true});
    m.push_back({"platen_rotation",
                 "flexible membrane and a platen free to tilt about the ram tip",
                 "earlier, sharper softening after the peak as a single shear band forms",
                 {kStiffness, kFriction},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(p[0], p[1]);
                   s.form = "membrane";
                   s.platenTilts = true;
                   return s;
                 },
                 true});
    m.push_back({"particle_shape",
                 "irregular avatars (semi-axes 0.7-1, bumps) instead of spheres: interlocking",
                 "higher critical-state and peak stress ratios at the same friction, more "
                 "dilation; at one relative density a denser packing",
                 {kStiffness, kFriction},
                 [](const std::vector<double>& p) {
                   ModelSettings s;
                   s.contact = linear(p[0], p[1]);
                   s.shape = "irregular";
                   return s;
                 }});
    return m;
  }();
  return models;
}

const Mechanism& findModel(const std::string& id) {
  std::string known;
  for (const Mechanism& m : modelRegistry()) {
    if (m.id == id) return m;
    known += (known.empty() ? "" : ", ") + m.id;
  }
  throw std::invalid_argument("unknown model '" + id + "'; known: " + known);
}

ParameterBox parameterBox(const Mechanism& model) {
  ParameterBox b;
  for (const ModelParameter& p : model.parameters) {
    b.lower.push_back(p.lower);
    b.upper.push_back(p.upper);
    b.logScale.push_back(p.logScale);
  }
  return b;
}

std::size_t extraParameters(const Mechanism& model) {
  const std::size_t base = modelRegistry().front().parameters.size();
  return model.parameters.size() > base ? model.parameters.size() - base : 0;
}

}  // namespace avatar
