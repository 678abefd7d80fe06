#pragma once
// Shu's isentropic vortex (Shu 1998; Yee, Sandham & Djomehri 1999): a smooth, exact, unsteady
// solution of the 2D Euler equations, the standard convergence test for inviscid schemes.
// With r the distance to the vortex centre x_c(t) = x_c(0) + u_∞ t and T = p/ρ:
//   δu = −β/(2π) exp((1 − r²)/2) (y − y_c),   δv = β/(2π) exp((1 − r²)/2) (x − x_c)
//   δT = −(γ − 1) β² / (8 γ π²) exp(1 − r²)
//   T = T_∞ + δT,  p/ρ^γ = p_∞/ρ_∞^γ  ⇒  ρ = (T / S)^{1/(γ−1)}, S = p_∞/ρ_∞^γ, p = ρ T.
// δT follows from radial equilibrium dp/dr = ρ u_θ²/r with isentropy, dp = ρ γ/(γ−1) dT, and
// does not depend on the entropy level S. In a periodic box the exact solution at time t is the
// initial field translated by u_∞ t with periodic wrap; the vortex decays like exp(−r²/2), so
// the nearest periodic image of the centre is used and the others are neglected (at r = 5 the
// perturbation is ~e^{-12}·β/(2π)·5 ≈ 5e-6 for β = 5: below discretisation errors of interest).
#include <cmath>

#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

struct IsentropicVortex {
  Real beta = 5.0;
  Real gamma = 1.4;
  Real rho_inf = 1.0;
  Real p_inf = 1.0;
  Vec<2> velocity{1.0, 1.0};  // free-stream u_∞
  Vec<2> center{5.0, 5.0};    // centre at t = 0

  using Primitive = Euler<2>::Primitive;  // (ρ, u, v, p)

  // Vortex centre at time t, wrapped into [lo, hi).
  Vec<2> center_at(Real t, const Vec<2>& lo, const Vec<2>& hi) const {
    Vec<2> c = center + velocity * t;
    for (int k = 0; k < 2; ++k) {
      const Real L = hi(k) - lo(k);
      c(k) = lo(k) + (c(k) - lo(k)) - L * std::floor((c(k) - lo(k)) / L);
    }
    return c;
  }

  // Exact primitive state (ρ, u, v, p) at x, time t, in the periodic box [lo, hi].
  Primitive primitive(const Vec<2>& x, Real t, const Vec<2>& lo, const Vec<2>& hi) const {
    const Vec<2> c = center_at(t, lo, hi);
    Vec<2> d = x - c;
    for (int k = 0; k < 2; ++k) {  // nearest periodic image of the centre
      const Real L = hi(k) - lo(k);
      d(k) -= L * std::round(d(k) / L);
    }
    const Real r2 = d.squaredNorm();
    const Real pi = 3.14159265358979323846;
    const Real a = beta / (2.0 * pi) * std::exp(0.5 * (1.0 - r2));
    const Real dT = -(gamma - 1.0) * beta * beta / (8.0 * gamma * pi * pi) * std::exp(1.0 - r2);
    const Real T = p_inf / rho_inf + dT;
    const Real S = p_inf / std::pow(rho_inf, gamma);
    const Real rho = std::pow(T / S, 1.0 / (gamma - 1.0));
    Primitive q;
    q << rho, velocity(0) - a * d(1), velocity(1) + a * d(0), rho * T;
    return q;
  }
};

}  // namespace mlsale
