#pragma once
// Viscosity law and heat conductivity of FlowPhysics in the form the diffusive flux, its
// Jacobian and the diffusion preconditioner evaluate them, and the no-slip wall penalty they
// share (internal to lib/semidiscrete).
#include <cmath>

#include "scheme/scheme_settings.hpp"
#include "semidiscrete/flow_physics.hpp"

namespace mlsale::detail {

template <int Dim>
struct ViscousCoefficients {
  Real mu = 0, T_ref = 1, S = 0, bulk_ratio = 0, cp_over_pr = 0;
  bool sutherland = false;
};

template <int Dim>
ViscousCoefficients<Dim> coefficients(const FlowPhysics<Dim>& ph) {
  ViscousCoefficients<Dim> c;
  c.mu = ph.mu;
  c.T_ref = ph.T_ref;
  c.S = ph.sutherland_S;
  c.bulk_ratio = ph.bulk_ratio;
  c.cp_over_pr = ph.gas.cp() / ph.prandtl;
  c.sutherland = ph.viscosity_law == ViscosityLaw::sutherland;
  return c;
}

template <class S, int Dim>
S viscosity(const S& T, const ViscousCoefficients<Dim>& c) {
  if (!c.sutherland) return S(c.mu);
  const S r = T / S(c.T_ref);
  using std::sqrt;  // Real here; AutoDiffScalar brings its own sqrt by ADL
  return S(c.mu) * r * sqrt(r) * S(c.T_ref + c.S) / (T + S(c.S));
}

// Wall penalty of the viscous wall flux (diffusive_term.cpp): grad w_b = grad w(x_q) +
// pen (w_b - w(x_q)) n with pen = 2 / dx_q, the two-point difference over half a local spacing
// dx_q = h_q / (h/dx). The scale 2 (h/dx) is what the diffusion preconditioner multiplies its
// coefficients by before dividing by h_q (the same operations in the same order as before).
inline Real wall_penalty_scale(const SchemeSettings& s) { return 2 * s.effective_h_over_dx(); }
inline Real wall_penalty(const SchemeSettings& s, Real h_q) { return wall_penalty_scale(s) / h_q; }

}  // namespace mlsale::detail
