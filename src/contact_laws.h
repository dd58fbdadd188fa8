// The built-in contact laws (registered in contact_law_registry.cpp).
#pragma once

#include "avatar/dem/contact_model.h"

namespace avatar {

/// F = k_n overlap (Kawamoto et al. 2016 per node; the classic linear spring per pair).
class LinearNormalLaw : public NormalLaw {
 public:
  explicit LinearNormalLaw(double stiffness_N_m) : k_(stiffness_N_m) {}
  void force(const ContactGeometry& g, double& f, double& k) const override {
    f = k_ * g.overlap_m;
    k = k_;
  }

 private:
  double k_;
};

/// Hertz: F = 4/3 E* sqrt(R*) overlap^1.5, R* from the local radii of curvature of the two
/// level sets, E* = E / (2 (1 - nu^2)) for two sides of the same material.
class HertzNormalLaw : public NormalLaw {
 public:
  HertzNormalLaw(double young_Pa, double poisson);
  void force(const ContactGeometry& g, double& f, double& k) const override;
  bool needsCurvature() const override { return true; }

 private:
  double effectiveModulus_Pa_;
};

/// Coulomb friction with a shear spring (Cundall and Strack): the stored shear force is turned
/// into the current tangent plane (keeping its size), incremented by -k_s times the tangential
/// displacement of the step, and capped at mu F_n.
class CoulombTangentialLaw : public TangentialLaw {
 public:
  CoulombTangentialLaw(double shearStiffness_N_m, double friction)
      : ks_(shearStiffness_N_m), mu_(friction) {}
  Eigen::Vector3d force(const ContactGeometry& g, double normalForce_N, double dt_s,
                        ContactHistory& history) const override;

 private:
  double ks_, mu_;
};

/// Frictionless contacts.
class NoTangentialLaw : public TangentialLaw {
 public:
  Eigen::Vector3d force(const ContactGeometry&, double, double, ContactHistory& h) const override {
    h.shearForce_N.setZero();
    return Eigen::Vector3d::Zero();
  }
};

}  // namespace avatar
