#pragma once
// Rusanov / local Lax–Friedrichs flux for a moving interface:
//   G = ½ (F_w(U_L) + F_w(U_R))·n − ½ a (U_R − U_L),
//   a = max(|u_L·n − w·n| + c_L, |u_R·n − w·n| + c_R),
// i.e. the largest characteristic speed of F_w·n (Eq. 5), which is measured relative to the
// interface. The dissipation ½ a ΔU is monotone in U, hence entropy-dissipative.
#include <algorithm>
#include <cmath>

#include "riemann/interface_state.hpp"

namespace mlsale {

struct Rusanov {
  template <int Dim>
  static typename Euler<Dim>::State flux(const typename Euler<Dim>::State& UL,
                                         const typename Euler<Dim>::State& UR, const Vec<Dim>& n,
                                         const Vec<Dim>& w, const IdealGas& gas) {
    const riemann_detail::SideState<Dim> L(UL, n, gas), R(UR, n, gas);
    const Real xi = w.dot(n);
    const Real a = std::max(std::abs(L.un - xi) + L.c, std::abs(R.un - xi) + R.c);
    return 0.5 * (Euler<Dim>::flux(UL, L.p, n) + Euler<Dim>::flux(UR, R.p, n)) -
           0.5 * xi * (UL + UR) - 0.5 * a * (UR - UL);
  }
};

}  // namespace mlsale
