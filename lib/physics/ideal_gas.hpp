#pragma once
// Calorically perfect ideal gas: p = (γ − 1) ρ e, e = c_v T, c_v = R / (γ − 1).
// Closes the Euler/Navier–Stokes system of §2 (Eq. 1: E = e + ½|u|², H = E + p/ρ).
#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/types.hpp"

namespace mlsale {

struct IdealGas {
  Real gamma = 1.4;
  Real R = 1.0;  // specific gas constant; 1 in the nondimensional cases

  IdealGas() = default;
  // Validates once at construction so the per-pair functions below need no checks.
  explicit IdealGas(Real gamma_, Real R_ = 1.0) : gamma(gamma_), R(R_) {
    if (!(gamma > 1.0) || !std::isfinite(gamma))
      throw ConfigError("IdealGas: gamma must be > 1, got " + std::to_string(gamma));
    if (!(R > 0.0) || !std::isfinite(R))
      throw ConfigError("IdealGas: gas constant R must be > 0, got " + std::to_string(R));
  }

  Real cv() const { return R / (gamma - 1.0); }
  Real cp() const { return gamma * cv(); }

  // p(ρ, e) = (γ − 1) ρ e
  Real pressure(Real rho, Real e) const { return (gamma - 1.0) * rho * e; }
  // e(ρ, p) = p / ((γ − 1) ρ)
  Real internal_energy(Real rho, Real p) const { return p / ((gamma - 1.0) * rho); }
  // T = p / (ρ R) (equivalently e / c_v)
  Real temperature(Real rho, Real p) const { return p / (rho * R); }
  Real temperature_from_energy(Real e) const { return e / cv(); }
  // c = sqrt(γ p / ρ); the caller guarantees ρ, p > 0 (see Euler::check).
  Real sound_speed(Real rho, Real p) const { return std::sqrt(gamma * p / rho); }
};

}  // namespace mlsale
