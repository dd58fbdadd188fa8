// Contact laws as small plug-ins: a normal law, a tangential law and optional damping and rolling
// resistance, assembled by name from one registry (contact_law_registry.cpp). The contact loop
// only calls ContactModel::evaluate(); adding a law means adding a class and one registry line.
//
// Conventions (SI, world frame): a contact is between side A and side B; `normal` is the unit
// vector that pushes A away from B; forces are those on A (B gets the opposite).
#pragma once

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace avatar {

/// Explicit geometry and kinematics of one contact (a node of one grain inside the other in
/// per-node mode, or a pair's deepest point in per-pair mode).
struct ContactGeometry {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double overlap_m = 0.0;  ///< > 0 when touching
  /// Local radii of curvature at the contact (infinity: flat). Filled only when a law asks.
  double radiusA_m = std::numeric_limits<double>::infinity();
  double radiusB_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d relativeVelocity_m_s = Eigen::Vector3d::Zero();  ///< A's material point minus B's
  Eigen::Vector3d relativeAngularVelocity_rad_s = Eigen::Vector3d::Zero();  ///< omega_A - omega_B
  double effectiveMass_kg = 0.0;  ///< m_A m_B / (m_A + m_B) (m_A against a wall)
};

/// State a contact carries from step to step.
struct ContactHistory {
  Eigen::Vector3d shearForce_N = Eigen::Vector3d::Zero();
};

struct ContactForce {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();     ///< on A, at the contact point
  Eigen::Vector3d momentA_Nm = Eigen::Vector3d::Zero();  ///< extra pure moment on A (rolling)
  double normalForce_N = 0.0;                            ///< magnitude of the normal part
  double stiffness_N_m = 0.0;                            ///< normal tangent stiffness (time step)
};

/// Every parameter any registered law reads. Which ones matter depends on the laws chosen.
struct ContactParameters {
  std::string normalLaw = "linear";       ///< "linear" | "hertz"
  std::string tangentialLaw = "coulomb";  ///< "coulomb" | "none"
  double normalStiffness_N_m = 1e5;       ///< linear: F = k_n overlap
  double youngModulus_Pa = 7e10;          ///< hertz: E of both sides
  double poissonRatio = 0.25;             ///< hertz
  double shearStiffness_N_m = 7e4;        ///< coulomb: shear spring per contact
  double friction = 0.3;                  ///< coulomb: mu
  double restitution = 1.0;               ///< < 1 adds a normal dashpot giving this restitution
  double rollingFriction = 0.0;           ///< > 0: rolling resistance moment mu_r R* F_n
};

class NormalLaw {
 public:
  virtual ~NormalLaw() = default;
  /// Elastic normal force magnitude (N) and its derivative d F / d overlap (N/m).
  virtual void force(const ContactGeometry& g, double& force_N, double& stiffness_N_m) const = 0;
  /// Whether geometry must carry the radii of curvature.
  virtual bool needsCurvature() const { return false; }
};

class TangentialLaw {
 public:
  virtual ~TangentialLaw() = default;
  /// Updates the history over one step of length dt_s and returns the tangential force on A.
  virtual Eigen::Vector3d force(const ContactGeometry& g, double normalForce_N, double dt_s,
                                ContactHistory& history) const = 0;
};

/// A normal law, a tangential law, and the optional dashpot and rolling resistance.
class ContactModel {
 public:
  explicit ContactModel(const ContactParameters& parameters);
  const ContactParameters& parameters() const { return parameters_; }
  bool needsCurvature() const {
    return normal_->needsCurvature() || parameters_.rollingFriction > 0.0;
  }
  /// Force on A for one contact over one step; updates the history.
  ContactForce evaluate(const ContactGeometry& g, double dt_s, ContactHistory& history) const;
  /// Normal stiffness (N/m) at an overlap of `overlap_m` between surfaces of radius `radius_m`:
  /// used by the critical time-step estimate.
  double nominalStiffness_N_m(double overlap_m, double radius_m) const;

 private:
  ContactParameters parameters_;
  std::unique_ptr<NormalLaw> normal_;
  std::unique_ptr<TangentialLaw> tangential_;
  double dampingRatio_ = 0.0;  ///< of the normal dashpot, from the restitution coefficient
};

/// The registry: name -> factory. Throws std::invalid_argument listing the known names.
std::unique_ptr<NormalLaw> makeNormalLaw(const ContactParameters& p);
std::unique_ptr<TangentialLaw> makeTangentialLaw(const ContactParameters& p);
std::vector<std::string> normalLawNames();
std::vector<std::string> tangentialLawNames();

/// Damping ratio of a linear spring-dashpot whose restitution coefficient is e (0 < e <= 1).
double dampingRatioForRestitution(double e);

/// Effective radius 1 / (1/R_A + 1/R_B), infinity when both are flat.
double effectiveRadius_m(double radiusA_m, double radiusB_m);

}  // namespace avatar
