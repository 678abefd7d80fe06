#include "analysis/exact_riemann.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

ExactRiemann::ExactRiemann(const Primitive& left, const Primitive& right, Real gamma)
    : rhoL_(left(0)),
      uL_(left(1)),
      pL_(left(2)),
      rhoR_(right(0)),
      uR_(right(1)),
      pR_(right(2)),
      g_(gamma) {
  if (!(g_ > 1.0)) throw ConfigError("ExactRiemann: gamma must be > 1");
  if (!(rhoL_ > 0 && pL_ > 0 && rhoR_ > 0 && pR_ > 0)) {
    std::ostringstream os;
    os << "ExactRiemann: density and pressure must be positive, got left (" << rhoL_ << ", " << pL_
       << "), right (" << rhoR_ << ", " << pR_ << ")";
    throw ConfigError(os.str());
  }
  cL_ = std::sqrt(g_ * pL_ / rhoL_);
  cR_ = std::sqrt(g_ * pR_ / rhoR_);
  const Real du = uR_ - uL_;
  // Pressure positivity condition (Toro §4.6): otherwise the two rarefactions open vacuum.
  if (2.0 * (cL_ + cR_) / (g_ - 1.0) <= du)
    throw NumericalError("ExactRiemann: initial data generate vacuum (not supported)");

  // Initial guess: two-rarefaction approximation (Toro §4.3.2), exact when both waves are
  // rarefactions. f is increasing and concave in p, so from a guess below p* (the TRRS value is
  // below it when shocks are present) Newton converges monotonically from below.
  const Real z = (g_ - 1.0) / (2.0 * g_);
  const Real p_trrs = std::pow(
      (cL_ + cR_ - 0.5 * (g_ - 1.0) * du) / (cL_ / std::pow(pL_, z) + cR_ / std::pow(pR_, z)),
      1.0 / z);
  Real p = std::max(p_trrs, 1e-10 * std::min(pL_, pR_));

  // Newton iteration on f(p) = f_L + f_R + Δu (Toro §4.3.2), relative change below 1e-13.
  const int max_iter = 100;
  for (iterations_ = 1; iterations_ <= max_iter; ++iterations_) {
    Real fL, dfL, fR, dfR;
    pressure_function(p, rhoL_, pL_, cL_, fL, dfL);
    pressure_function(p, rhoR_, pR_, cR_, fR, dfR);
    Real p_new = p - (fL + fR + du) / (dfL + dfR);
    if (p_new <= 0.0) p_new = 0.5 * p;  // keep the iterate admissible
    const Real change = 2.0 * std::abs(p_new - p) / (p_new + p);
    p = p_new;
    if (change < 1e-13) break;
  }
  if (iterations_ > max_iter)
    throw NumericalError("ExactRiemann: Newton iteration for p* did not converge");
  p_star_ = p;
  Real fL, dfL, fR, dfR;
  pressure_function(p, rhoL_, pL_, cL_, fL, dfL);
  pressure_function(p, rhoR_, pR_, cR_, fR, dfR);
  u_star_ = 0.5 * (uL_ + uR_) + 0.5 * (fR - fL);  // Toro Eq. 4.9
  rho_star_left_ = star_density(rhoL_, pL_);
  rho_star_right_ = star_density(rhoR_, pR_);
}

void ExactRiemann::pressure_function(Real p, Real rho, Real pk, Real ck, Real& f, Real& df) const {
  if (p > pk) {  // shock (Toro §4.2.1)
    const Real A = 2.0 / ((g_ + 1.0) * rho), B = (g_ - 1.0) / (g_ + 1.0) * pk;
    const Real s = std::sqrt(A / (p + B));
    f = (p - pk) * s;
    df = s * (1.0 - 0.5 * (p - pk) / (p + B));
  } else {  // rarefaction (Toro §4.2.2)
    const Real r = p / pk;
    f = 2.0 * ck / (g_ - 1.0) * (std::pow(r, (g_ - 1.0) / (2.0 * g_)) - 1.0);
    df = 1.0 / (rho * ck) * std::pow(r, -(g_ + 1.0) / (2.0 * g_));
  }
}

Real ExactRiemann::star_density(Real rho, Real pk) const {
  const Real r = p_star_ / pk;
  if (p_star_ > pk) {  // shock (Toro §4.4)
    const Real gr = (g_ - 1.0) / (g_ + 1.0);
    return rho * (r + gr) / (gr * r + 1.0);
  }
  return rho * std::pow(r, 1.0 / g_);  // isentropic (Toro §4.4)
}

ExactRiemann::Primitive ExactRiemann::sample(Real xi) const {
  const Real g = g_;
  Primitive q;
  if (xi <= u_star_) {    // left of the contact
    if (p_star_ > pL_) {  // left shock, Toro §4.5
      const Real SL =
          uL_ - cL_ * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / pL_ + (g - 1.0) / (2.0 * g));
      if (xi <= SL)
        q << rhoL_, uL_, pL_;
      else
        q << rho_star_left_, u_star_, p_star_;
    } else {  // left rarefaction, Toro §4.5
      const Real head = uL_ - cL_;
      const Real c_star = cL_ * std::pow(p_star_ / pL_, (g - 1.0) / (2.0 * g));
      const Real tail = u_star_ - c_star;
      if (xi <= head) {
        q << rhoL_, uL_, pL_;
      } else if (xi >= tail) {
        q << rho_star_left_, u_star_, p_star_;
      } else {
        const Real c = 2.0 / (g + 1.0) * (cL_ + 0.5 * (g - 1.0) * (uL_ - xi));
        const Real u = 2.0 / (g + 1.0) * (cL_ + 0.5 * (g - 1.0) * uL_ + xi);
        const Real rho = rhoL_ * std::pow(c / cL_, 2.0 / (g - 1.0));
        q << rho, u, pL_ * std::pow(c / cL_, 2.0 * g / (g - 1.0));
      }
    }
  } else {                // right of the contact
    if (p_star_ > pR_) {  // right shock, Toro §4.5
      const Real SR =
          uR_ + cR_ * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / pR_ + (g - 1.0) / (2.0 * g));
      if (xi >= SR)
        q << rhoR_, uR_, pR_;
      else
        q << rho_star_right_, u_star_, p_star_;
    } else {  // right rarefaction, Toro §4.5
      const Real head = uR_ + cR_;
      const Real c_star = cR_ * std::pow(p_star_ / pR_, (g - 1.0) / (2.0 * g));
      const Real tail = u_star_ + c_star;
      if (xi >= head) {
        q << rhoR_, uR_, pR_;
      } else if (xi <= tail) {
        q << rho_star_right_, u_star_, p_star_;
      } else {
        const Real c = 2.0 / (g + 1.0) * (cR_ - 0.5 * (g - 1.0) * (uR_ - xi));
        const Real u = 2.0 / (g + 1.0) * (-cR_ + 0.5 * (g - 1.0) * uR_ + xi);
        const Real rho = rhoR_ * std::pow(c / cR_, 2.0 / (g - 1.0));
        q << rho, u, pR_ * std::pow(c / cR_, 2.0 * g / (g - 1.0));
      }
    }
  }
  return q;
}

}  // namespace mlsale
