#pragma once
// The decaying Taylor–Green vortex (Taylor & Green 1937, in its 2D periodic form): an exact
// solution of the incompressible Navier–Stokes equations on the periodic square of side L, with
// k = 2π/L and ν = U L / Re,
//   u =  U sin(k x) cos(k y) F(t),   v = −U cos(k x) sin(k y) F(t),   F(t) = exp(−2 ν k² t),
//   p = p0 + ρ0 U²/4 (cos 2kx + cos 2ky) F(t)².
// (u·∇)u is a pure gradient, balanced by ∇p, so the velocity decays as one Fourier mode of
// |k|² = 2k² under viscous diffusion. For Dim = 3 it is the same flow extruded along z (w = 0),
// still exact. The compressible drivers run it at Mach Ma with p0 = ρ0 U² / (γ Ma²): an O(Ma²)
// modelling floor. tests/test_exact_solutions.cpp checks both equations by finite differences.
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
struct TaylorGreenVortex {
  static_assert(Dim >= 2, "TaylorGreenVortex: the vortex needs two directions");
  Real re = 100;  // U L / ν
  Real speed = 1, length = 1, density = 1;
  Real p0 = 1;  // background pressure

  Real wavenumber() const;
  Real decay(Real t) const;  // F(t)
  Vec<Dim> velocity(const Vec<Dim>& x, Real t) const;
  Real pressure(const Vec<Dim>& x, Real t) const;
  typename Euler<Dim>::Primitive primitive(const Vec<Dim>& x, Real t) const;
  // Root mean square of |u| over the periodic box (the volume-weighted L2 norm of flow_errors):
  // U F(t) / √2.
  Real velocity_rms(Real t) const;
};

}  // namespace mlsale
