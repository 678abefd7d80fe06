#pragma once
// The Arnold–Beltrami–Childress (ABC) flow as a decaying Beltrami flow: an exact solution of the
// 3D incompressible Navier–Stokes equations on the periodic cube of side L, k = 2π/L, ν = U L / Re,
//   u = U F(t) (A sin kz + C cos ky,  B sin kx + A cos kz,  C sin ky + B cos kx),
//   F(t) = exp(−ν k² t),   p = p0 − ρ0 |u|² / 2.
// The field is an eigenfunction of the curl, ∇×u = k u, so u × ω = 0 and
// (u·∇)u = ∇(|u|²/2) − u × ω = ∇(|u|²/2): the Bernoulli pressure balances the advection exactly,
// ∇·u = 0, and Δu = −k² u leaves pure viscous decay at the rate ν k². The compressible driver
// runs it at Mach Ma with p0 = ρ0 U² / (γ Ma²): an O(Ma²) modelling floor, as for Taylor–Green.
// tests/test_exact_solutions.cpp checks both equations by finite differences.
#include <cmath>

#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

struct BeltramiFlow {
  Real re = 10;  // U L / ν
  Real a = 1, b = 1, c = 1;
  Real speed = 1, length = 1, density = 1;
  Real p0 = 1;  // background pressure

  using Primitive = Euler<3>::Primitive;  // (ρ, u, v, w, p)

  Real wavenumber() const { return 2 * M_PI / length; }
  Real viscosity() const { return speed * length / re; }
  Real decay(Real t) const {  // F(t)
    const Real k = wavenumber();
    return std::exp(-viscosity() * k * k * t);
  }
  // One e-folding time of the velocity, 1 / (ν k²).
  Real efolding_time() const {
    const Real k = wavenumber();
    return 1 / (viscosity() * k * k);
  }
  Vec<3> velocity(const Vec<3>& x, Real t) const {
    const Real k = wavenumber(), s = speed * decay(t);
    return s * Vec<3>(a * std::sin(k * x[2]) + c * std::cos(k * x[1]),
                      b * std::sin(k * x[0]) + a * std::cos(k * x[2]),
                      c * std::sin(k * x[1]) + b * std::cos(k * x[0]));
  }
  Real pressure(const Vec<3>& x, Real t) const {
    return p0 - 0.5 * density * velocity(x, t).squaredNorm();
  }
  Primitive primitive(const Vec<3>& x, Real t) const {
    return Euler<3>::primitive(density, velocity(x, t), pressure(x, t));
  }
  // Root mean square of |u| over the periodic cube: the cross terms average out, each of A², B²,
  // C² appears twice with mean 1/2, so U F(t) √(A² + B² + C²).
  Real velocity_rms(Real t) const { return speed * decay(t) * std::sqrt(a * a + b * b + c * c); }
};

}  // namespace mlsale
