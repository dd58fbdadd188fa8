#include "avatar/dem/contact_laws.h"

#include <cmath>

namespace avatar {

HertzNormalLaw::HertzNormalLaw(double young_Pa, double poisson)
    : effectiveModulus_Pa_(young_Pa / (2.0 * (1.0 - poisson * poisson))) {}

void HertzNormalLaw::force(const ContactGeometry& g, double& f, double& k) const {
  const double r = effectiveRadius_m(g.radiusA_m, g.radiusB_m);
  // Flat against flat has no Hertz radius; treat it as the radius of a very blunt contact.
  const double rEff = std::isfinite(r) ? r : 1e3 * g.overlap_m + 1.0;
  const double a = std::sqrt(rEff * g.overlap_m);  // contact radius
  f = 4.0 / 3.0 * effectiveModulus_Pa_ * a * g.overlap_m;
  k = 2.0 * effectiveModulus_Pa_ * a;
}

Eigen::Vector3d CoulombTangentialLaw::force(const ContactGeometry& g, double fn, double dt_s,
                                            ContactHistory& h) const {
  const Eigen::Vector3d& n = g.normal;
  Eigen::Vector3d fs = h.shearForce_N;
  // Turn the stored force into the new tangent plane, keeping its magnitude.
  const double before = fs.norm();
  fs -= fs.dot(n) * n;
  const double after = fs.norm();
  if (after > 0.0) fs *= before / after;
  const Eigen::Vector3d vt = g.relativeVelocity_m_s - g.relativeVelocity_m_s.dot(n) * n;
  fs -= ks_ * dt_s * vt;
  const double cap = mu_ * std::max(fn, 0.0);
  const double size = fs.norm();
  if (size > cap) fs *= size > 0.0 ? cap / size : 0.0;
  h.shearForce_N = fs;
  return fs;
}

double effectiveRadius_m(double ra, double rb) {
  const double inv = (std::isfinite(ra) ? 1.0 / ra : 0.0) + (std::isfinite(rb) ? 1.0 / rb : 0.0);
  return inv > 0.0 ? 1.0 / inv : std::numeric_limits<double>::infinity();
}

double dampingRatioForRestitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

ContactModel::ContactModel(const ContactParameters& p)
    : parameters_(p),
      normal_(makeNormalLaw(p)),
      tangential_(makeTangentialLaw(p)),
      dampingRatio_(dampingRatioForRestitution(p.restitution)) {}

ContactForce ContactModel::evaluate(const ContactGeometry& g, double dt_s,
                                    ContactHistory& history) const {
  ContactForce out;
  double fn = 0.0, kn = 0.0;
  normal_->force(g, fn, kn);
  if (dampingRatio_ > 0.0 && g.effectiveMass_kg > 0.0) {
    // Dashpot on the normal speed (the classic linear spring-dashpot, whose restitution is the
    // closed form of dampingRatioForRestitution). The total may turn slightly attractive at the
    // end of a contact, as in that model; clamping it at zero would raise the restitution.
    const double vn = g.relativeVelocity_m_s.dot(g.normal);
    fn -= 2.0 * dampingRatio_ * std::sqrt(g.effectiveMass_kg * kn) * vn;
  }
  out.normalForce_N = fn;
  out.stiffness_N_m = kn;
  out.force_N = fn * g.normal + tangential_->force(g, fn, dt_s, history);
  if (parameters_.rollingFriction > 0.0) {
    const Eigen::Vector3d& w = g.relativeAngularVelocity_rad_s;
    const double size = w.norm();
    const double r = effectiveRadius_m(g.radiusA_m, g.radiusB_m);
    if (size > 0.0 && std::isfinite(r))
      out.momentA_Nm = -parameters_.rollingFriction * r * fn * w / size;
  }
  return out;
}

double ContactModel::nominalStiffness_N_m(double overlap_m, double radius_m) const {
  ContactGeometry g;
  g.overlap_m = overlap_m;
  g.radiusA_m = g.radiusB_m = radius_m;
  double f = 0.0, k = 0.0;
  normal_->force(g, f, k);
  return k * (1.0 + 2.0 * dampingRatio_);
}

}  // namespace avatar
