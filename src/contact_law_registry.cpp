// The one place where contact laws are registered by name.
#include "avatar/dem/contact_laws.h"

#include <stdexcept>

namespace avatar {
namespace {

using NormalFactory = std::function<std::unique_ptr<NormalLaw>(const ContactParameters&)>;
using TangentialFactory = std::function<std::unique_ptr<TangentialLaw>(const ContactParameters&)>;

const std::map<std::string, NormalFactory>& normalLaws() {
  static const std::map<std::string, NormalFactory> laws = {
      {"linear",
       [](const ContactParameters& p) {
         return std::make_unique<LinearNormalLaw>(p.normalStiffness_N_m);
       }},
      {"hertz",
       [](const ContactParameters& p) {
         return std::make_unique<HertzNormalLaw>(p.youngModulus_Pa, p.poissonRatio);
       }},
  };
  return laws;
}

const std::map<std::string, TangentialFactory>& tangentialLaws() {
  static const std::map<std::string, TangentialFactory> laws = {
      {"coulomb",
       [](const ContactParameters& p) {
         return std::make_unique<CoulombTangentialLaw>(p.shearStiffness_N_m, p.friction);
       }},
      {"none", [](const ContactParameters&) { return std::make_unique<NoTangentialLaw>(); }},
  };
  return laws;
}

template <class Map>
std::vector<std::string> names(const Map& m) {
  std::vector<std::string> out;
  for (const auto& kv : m) out.push_back(kv.first);
  return out;
}

template <class Map>
[[noreturn]] void unknown(const char* kind, const std::string& name, const Map& m) {
  std::string known;
  for (const auto& n : names(m)) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(std::string("unknown ") + kind + " law '" + name +
                              "' (known: " + known + ")");
}

void check(const char* field, double value, bool positive) {
  if (!std::isfinite(value) || value < 0.0 || (positive && value == 0.0))
    throw std::invalid_argument(std::string("contact parameter ") + field + " = " +
                                std::to_string(value) +
                                (positive ? " must be positive" : " must be >= 0"));
}

}  // namespace

std::unique_ptr<NormalLaw> makeNormalLaw(const ContactParameters& p) {
  const auto it = normalLaws().find(p.normalLaw);
  if (it == normalLaws().end()) unknown("normal", p.normalLaw, normalLaws());
  if (p.normalLaw == "linear") check("normal stiffness (N/m)", p.normalStiffness_N_m, true);
  if (p.normalLaw == "hertz") {
    check("Young's modulus (Pa)", p.youngModulus_Pa, true);
    if (!(p.poissonRatio > -1.0 && p.poissonRatio < 0.5))
      throw std::invalid_argument("contact parameter Poisson's ratio must lie in (-1, 0.5)");
  }
  if (!(p.restitution > 0.0 && p.restitution <= 1.0))
    throw std::invalid_argument("contact parameter restitution must lie in (0, 1]");
  check("rolling friction", p.rollingFriction, false);
  return it->second(p);
}

std::unique_ptr<TangentialLaw> makeTangentialLaw(const ContactParameters& p) {
  const auto it = tangentialLaws().find(p.tangentialLaw);
  if (it == tangentialLaws().end()) unknown("tangential", p.tangentialLaw, tangentialLaws());
  if (p.tangentialLaw == "coulomb") {
    check("shear stiffness (N/m)", p.shearStiffness_N_m, false);
    check("friction coefficient", p.friction, false);
  }
  return it->second(p);
}

std::vector<std::string> normalLawNames() { return names(normalLaws()); }
std::vector<std::string> tangentialLawNames() { return names(tangentialLaws()); }

}  // namespace avatar
