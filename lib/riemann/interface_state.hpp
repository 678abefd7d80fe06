#pragma once
// Per-side quantities every moving-interface Riemann solver needs, computed once per pair.
// Speeds are kept absolute; each solver compares them with ξ = w·n, the speed of the interface
// along n, i.e. it samples the self-similar solution on the ray x/t = w·n (see docs/riemann.md).
#include <algorithm>
#include <cmath>

#include "physics/euler.hpp"

namespace mlsale {
namespace riemann_detail {

template <int Dim>
struct SideState {
  Real rho, p, c, H;  // density, pressure, sound speed, total enthalpy H = (ρE + p)/ρ
  Vec<Dim> u;         // velocity
  Real un;            // u·n

  SideState(const typename Euler<Dim>::State& U, const Vec<Dim>& n, const IdealGas& gas) {
    rho = U(0);
    u = Euler<Dim>::momentum(U) / rho;
    un = u.dot(n);
    p = Euler<Dim>::pressure(U, gas);
    c = gas.sound_speed(rho, p);
    H = (U(Dim + 1) + p) / rho;
  }
};

// Roe (1981) averages of two states: the unique averages for which
// F_E·n(UR) − F_E·n(UL) = Ã_n (UR − UL) holds for an ideal gas.
template <int Dim>
struct RoeAverage {
  Real rho, H, c, un;
  Vec<Dim> u;

  RoeAverage(const SideState<Dim>& L, const SideState<Dim>& R, const Vec<Dim>& n,
             const IdealGas& gas) {
    const Real sl = std::sqrt(L.rho), sr = std::sqrt(R.rho);
    const Real inv = 1.0 / (sl + sr);
    rho = sl * sr;
    u = (sl * L.u + sr * R.u) * inv;
    H = (sl * L.H + sr * R.H) * inv;
    un = u.dot(n);
    // c̃² > 0 for any two admissible states (it is a convex combination bounded below), but
    // guard the rounding case anyway: a zero c̃ would divide by zero in the wave strengths.
    c = std::sqrt(std::max((gas.gamma - 1.0) * (H - 0.5 * u.squaredNorm()), 1e-300));
  }
};

}  // namespace riemann_detail
}  // namespace mlsale
