#pragma once
// Reproducible random admissible Euler states, unit normals and interface velocities for the
// physics and Riemann unit tests (not a test executable: the glob only picks up test_*.cpp).
#include <random>

#include "physics/euler.hpp"

namespace mlsale::testing {

template <int D>
struct DimTag {
  static constexpr int value = D;
};

class RandomStates {
 public:
  explicit RandomStates(unsigned seed = 12345) : gen_(seed) {}

  Real uniform(Real a, Real b) { return std::uniform_real_distribution<Real>(a, b)(gen_); }

  template <int Dim>
  Vec<Dim> vector(Real a, Real b) {
    Vec<Dim> v;
    for (int k = 0; k < Dim; ++k) v(k) = uniform(a, b);
    return v;
  }

  template <int Dim>
  Vec<Dim> unit_normal() {
    for (;;) {
      const Vec<Dim> v = vector<Dim>(-1.0, 1.0);
      const Real r = v.norm();
      if (r > 0.1 && r <= 1.0) return v / r;
    }
  }

  // ρ, p ∈ [0.1, 10], |u_k| ≤ 3: Mach numbers from ~0 to well above 1.
  template <int Dim>
  typename Euler<Dim>::Primitive primitive() {
    return Euler<Dim>::primitive(uniform(0.1, 10.0), vector<Dim>(-3.0, 3.0), uniform(0.1, 10.0));
  }

  template <int Dim>
  typename Euler<Dim>::State state(const IdealGas& gas) {
    return Euler<Dim>::to_conserved(primitive<Dim>(), gas);
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace mlsale::testing
