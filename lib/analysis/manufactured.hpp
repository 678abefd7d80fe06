#pragma once
// A manufactured solution of the full 2D compressible Navier–Stokes system (Eq. 1: ideal gas,
// Newtonian stress with constant mu and bulk viscosity mu_v = bulk_ratio mu, Fourier heat flux
// k = mu c_p / Pr). Density, both velocity components and the temperature are travelling
// sinusoids,
//   f(x, y, t) = a + b sin(2 pi (k_x x + k_y y) + omega t + phi),
// periodic on the unit square, so every term of the equations is active. The source
//   S = dU/dt + div F(U) - div D(U, grad U)
// is assembled from hand-derived formulas: first derivatives by the chain rule carried in a
// small forward-mode jet (value, d/dx, d/dy, d/dt), second derivatives of u, v and T from the
// sinusoids' closed forms. tests/test_manufactured.cpp checks it against finite differences
// of independently written fluxes.
#include <array>
#include <cmath>

#include "core/types.hpp"
#include "physics/ideal_gas.hpp"

namespace mlsale {

struct Sinusoid {
  Real a = 0, b = 0, kx = 0, ky = 0, omega = 0, phi = 0;
  Real phase(Real x, Real y, Real t) const {
    return 2 * M_PI * (kx * x + ky * y) + omega * t + phi;
  }
  Real value(Real x, Real y, Real t) const { return a + b * std::sin(phase(x, y, t)); }
};

class ManufacturedNS2 {
 public:
  // T0 sets the mean temperature (sound speed sqrt(gamma R T0)); mu, bulk_ratio, prandtl as in
  // FlowPhysics.
  ManufacturedNS2(const IdealGas& gas, Real T0, Real mu, Real bulk_ratio, Real prandtl);

  // Primitive state (rho, u, v, p) at (x, t).
  std::array<Real, 4> primitive(const Vec<2>& x, Real t) const;
  // Source of (rho, rho u, rho v, rho E).
  void source(const Vec<2>& x, Real t, Real* S) const;

  const std::array<Sinusoid, 4>& fields() const { return f_; }  // rho, u, v, T

 private:
  IdealGas gas_;
  Real mu_, lambda_, k_;
  std::array<Sinusoid, 4> f_;
};

// The 3D counterpart (issue 20): density, the three velocity components and the temperature are
// travelling sinusoids a + b sin(2 pi k.x + omega t + phi) with wave vectors k in Z^3 (periodic
// on the unit cube), each varying in at least two directions. Same equations and parameters as
// ManufacturedNS2; the source is assembled with jets in (x, y, z, t) and the sinusoids' closed-
// form Hessians. tests/test_manufactured.cpp checks it against finite differences.
struct Sinusoid3 {
  Real a = 0, b = 0;
  std::array<Real, 3> k{};
  Real omega = 0, phi = 0;
  Real phase(const Vec<3>& x, Real t) const {
    return 2 * M_PI * (k[0] * x[0] + k[1] * x[1] + k[2] * x[2]) + omega * t + phi;
  }
  Real value(const Vec<3>& x, Real t) const { return a + b * std::sin(phase(x, t)); }
};

class ManufacturedNS3 {
 public:
  ManufacturedNS3(const IdealGas& gas, Real T0, Real mu, Real bulk_ratio, Real prandtl);

  // Primitive state (rho, u, v, w, p) at (x, t).
  std::array<Real, 5> primitive(const Vec<3>& x, Real t) const;
  // Source of (rho, rho u, rho v, rho w, rho E).
  void source(const Vec<3>& x, Real t, Real* S) const;

  const std::array<Sinusoid3, 5>& fields() const { return f_; }  // rho, u, v, w, T

 private:
  IdealGas gas_;
  Real mu_, lambda_, k_;
  std::array<Sinusoid3, 5> f_;
};

}  // namespace mlsale
