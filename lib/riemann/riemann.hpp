#pragma once
// Numerical fluxes for moving interfaces: G(U_L, U_R, n, w) ≈ F_w·n = F_E·n − (w·n) U (Eq. 5),
// with n the unit normal from L to R and w the interface velocity (w_ij of Eq. 15–20).
// Every solver is consistent, G(U, U, n, w) = F_w(U)·n, and conservative,
// G(U_L, U_R, n, w) = −G(U_R, U_L, −n, w), which is what makes Σ_j G_ij·A_ij of Eq. 15
// antisymmetric in i, j.
//
// Compile-time use: Hllc::flux(UL, UR, n, w, gas) etc. Runtime use (the scheme's setting):
// numerical_flux(solver, UL, UR, n, w, gas); the switch is outside the solvers' arithmetic and
// predicts perfectly inside a pair loop, so it costs nothing measurable.
#include <string>

#include "physics/euler.hpp"
#include "riemann/central.hpp"
#include "riemann/hllc.hpp"
#include "riemann/roe.hpp"
#include "riemann/rusanov.hpp"
#include "riemann/wave_speeds.hpp"

namespace mlsale {

enum class RiemannSolver { central, rusanov, hllc, roe };

// "central", "rusanov", "hllc", "roe"; throws ConfigError listing the valid names otherwise.
RiemannSolver riemann_solver_from_string(const std::string& name);
const char* to_string(RiemannSolver s);

template <int Dim>
inline typename Euler<Dim>::State numerical_flux(
    RiemannSolver solver, const typename Euler<Dim>::State& UL,
    const typename Euler<Dim>::State& UR, const Vec<Dim>& n, const Vec<Dim>& w, const IdealGas& gas,
    WaveSpeedEstimate hllc_speeds = WaveSpeedEstimate::einfeldt) {
  switch (solver) {
    case RiemannSolver::central:
      return Central::flux<Dim>(UL, UR, n, w, gas);
    case RiemannSolver::rusanov:
      return Rusanov::flux<Dim>(UL, UR, n, w, gas);
    case RiemannSolver::hllc:
      return Hllc::flux<Dim>(UL, UR, n, w, gas, hllc_speeds);
    case RiemannSolver::roe:
      return Roe::flux<Dim>(UL, UR, n, w, gas);
  }
  return Rusanov::flux<Dim>(UL, UR, n, w, gas);  // unreachable: all enumerators handled
}

}  // namespace mlsale
