#pragma once
// Viscosity law and heat conductivity of FlowPhysics in the form the diffusive flux, its
// Jacobian and the diffusion preconditioner evaluate them (internal to lib/semidiscrete).
#include <cmath>

#include "semidiscrete/operator.hpp"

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
  using std::sqrt;  // Real here; dual numbers bring their own sqrt by ADL
  return S(c.mu) * r * sqrt(r) * S(c.T_ref + c.S) / (T + S(c.S));
}

}  // namespace mlsale::detail
