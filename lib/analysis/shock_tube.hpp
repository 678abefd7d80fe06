#pragma once
// A shock tube: two uniform states at rest or moving along x, separated at t = 0 by a membrane
// at x = x0, in any Dim (the states are uniform across the tube). Its exact solution is the
// self-similar solution of the 1D Riemann problem (Toro 2009, ch. 4; ExactRiemann) sampled at
// ξ = (x − x0)/t, valid until the first wave reaches an end of the tube. Sod's problem (Sod
// 1978) is left = (1, 0, 1), right = (0.125, 0, 0.1), γ = 1.4, x0 = 0.5.
#include "analysis/exact_riemann.hpp"
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
class ShockTube {
 public:
  using Primitive1 = ExactRiemann::Primitive;  // (ρ, u, p)

  ShockTube(const Primitive1& left, const Primitive1& right, Real gamma, Real x0);
  static ShockTube sod() {
    return ShockTube(Primitive1(1.0, 0.0, 1.0), Primitive1(0.125, 0.0, 0.1), 1.4, 0.5);
  }

  // The initial states at t ≤ 0, the Riemann solution after.
  typename Euler<Dim>::Primitive primitive(const Vec<Dim>& x, Real t) const;
  const ExactRiemann& riemann() const { return exact_; }
  Real gamma() const { return gamma_; }

 private:
  Primitive1 left_, right_;
  Real gamma_, x0_;
  ExactRiemann exact_;
};

}  // namespace mlsale
