#pragma once
// Material data of Eq. 1 (ideal gas, body force, volumetric source, viscosity law, heat
// conduction) and the temperature of a conserved state.
#include <functional>

#include "physics/euler.hpp"

namespace mlsale {

// Dynamic viscosity as a function of temperature.
enum class ViscosityLaw { constant, sutherland };

// Material data of Eq. 1. mu = 0 is the Euler system: no implicit part is built.
template <int Dim>
struct FlowPhysics {
  IdealGas gas;
  Vec<Dim> body_force = Vec<Dim>::Zero();
  // Volumetric source S(x, t) of every conserved variable (manufactured solutions): fills
  // S[0..Dim+1]. Explicit part, integrated with one-point quadrature V_i S(x_i, t) like the body
  // force. Empty: none.
  std::function<void(const Vec<Dim>& x, Real t, Real* S)> source = nullptr;
  // constant: mu(T) = mu. sutherland: mu(T) = mu (T/T_ref)^(3/2) (T_ref + S)/(T + S).
  Real mu = 0;
  ViscosityLaw viscosity_law = ViscosityLaw::constant;
  Real T_ref = 1;
  Real sutherland_S = 0;
  // Bulk (volumetric) viscosity as a multiple of mu: mu_v = bulk_ratio * mu (0: Stokes).
  Real bulk_ratio = 0;
  // k = mu c_p / Pr (Fourier heat flux q = -k grad T).
  Real prandtl = 0.72;

  bool viscous() const { return mu > 0; }
  // Throws ConfigError on negative or non-finite coefficients.
  void validate() const;
};

// T(U) from the conserved variables of one particle, U or V U alike (V cancels in the ratios):
// u_b = (rho u_b) / rho, T = (rho E / rho - |u|^2 / 2) / c_v. Writes u when given.
template <int Dim>
inline Real temperature_of_conserved(const Real* U, Real cv, Real* u = nullptr) {
  const Real r = U[0];
  Real ke = 0;
  for (int b = 0; b < Dim; ++b) {
    const Real ub = U[1 + b] / r;
    if (u) u[b] = ub;
    ke += 0.5 * ub * ub;
  }
  return (U[Dim + 1] / r - ke) / cv;
}

}  // namespace mlsale
