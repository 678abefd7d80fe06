#pragma once
// Central flux G = ½ (F_w(U_L) + F_w(U_R))·n: the G_ij of Eq. 14 without dissipation. Stable
// only with added artificial dissipation or for smooth under-resolved-free flows; it is the
// reference the upwind fluxes are compared with.
#include "physics/euler.hpp"

namespace mlsale {

struct Central {
  template <int Dim>
  static typename Euler<Dim>::State flux(const typename Euler<Dim>::State& UL,
                                         const typename Euler<Dim>::State& UR, const Vec<Dim>& n,
                                         const Vec<Dim>& w, const IdealGas& gas) {
    return 0.5 * (Euler<Dim>::ale_flux(UL, n, w, gas) + Euler<Dim>::ale_flux(UR, n, w, gas));
  }
};

}  // namespace mlsale
