#pragma once
// Exact solution of the Riemann problem for the 1D Euler equations of an ideal gas (Toro 2009,
// ch. 4): p* from Newton iteration on f(p) = f_L(p) + f_R(p) + Δu = 0 (Toro Eq. 4.5), u* from
// Eq. 4.9, and the self-similar solution sampled at ξ = x/t (Toro §4.5). Used for Sod-type
// reference solutions and to check Riemann-solver fluxes against the Godunov flux.
// Not on a hot path: validation only, so it may throw.
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

class ExactRiemann {
 public:
  using Primitive = Euler<1>::Primitive;  // (ρ, u, p)

  // Throws ConfigError for non-positive ρ or p or γ ≤ 1, NumericalError where the data
  // generate vacuum (Toro §4.6: Δu ≥ 2(c_L + c_R)/(γ − 1)), which is not handled.
  ExactRiemann(const Primitive& left, const Primitive& right, Real gamma);

  Real p_star() const { return p_star_; }
  Real u_star() const { return u_star_; }
  // Densities either side of the contact.
  Real rho_star_left() const { return rho_star_left_; }
  Real rho_star_right() const { return rho_star_right_; }
  int iterations() const { return iterations_; }

  // (ρ, u, p) at ξ = x/t, the contact and waves centred at x = 0, t = 0.
  Primitive sample(Real xi) const;

 private:
  // Toro Eq. 4.6–4.7: f_K(p) and its derivative for the K side (shock or rarefaction branch).
  void pressure_function(Real p, Real rho, Real pk, Real ck, Real& f, Real& df) const;
  Real star_density(Real rho, Real pk) const;

  Real rhoL_, uL_, pL_, cL_, rhoR_, uR_, pR_, cR_;
  Real g_;
  Real p_star_ = 0, u_star_ = 0, rho_star_left_ = 0, rho_star_right_ = 0;
  int iterations_ = 0;
};

}  // namespace mlsale
