#pragma once
// Forward-mode dual numbers with N derivative slots, fixed size (no heap in a pair loop): the
// exact Jacobian of the diffusive flux (semidiscrete/diffusive_jacobian.cpp) differentiates the
// flux template written once on the scalar type. Measured against Eigen's AutoDiffScalar in
// docs/design-notes.md.
#include <cmath>

#include <Eigen/Core>

#include "core/types.hpp"

namespace mlsale {

template <int N>
struct Dual {
  Real v = 0;
  Eigen::Matrix<Real, N, 1> d = Eigen::Matrix<Real, N, 1>::Zero();
  Dual() = default;
  Dual(Real x) : v(x) {}  // NOLINT: constants promote implicitly
};
template <int N>
Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  a.v += b.v;
  a.d += b.d;
  return a;
}
template <int N>
Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  a.v -= b.v;
  a.d -= b.d;
  return a;
}
template <int N>
Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v * b.v;
  r.d = a.d * b.v + b.d * a.v;
  return r;
}
template <int N>
Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v / b.v;
  r.d = (a.d - r.v * b.d) / b.v;
  return r;
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  Dual<N> r;
  r.v = std::sqrt(a.v);
  r.d = a.d / (2 * r.v);
  return r;
}

}  // namespace mlsale
