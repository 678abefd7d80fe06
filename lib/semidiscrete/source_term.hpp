#pragma once
// SourceTerm: the body force and the volumetric source S(x, t) of Eq. 1, integrated with
// one-point quadrature, d(V_i U_i)/dt += V_i S_i (explicit part). source_term.cpp.
#include "semidiscrete/block_jacobian.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class SourceTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using State = Eigen::Matrix<Real, nvar, 1>;

  // The sources at time t into the V U block of ydot (y: the state, for the masses V_i rho_i).
  void add(const TermContext<Dim>& c, Real t, const Real* y, Real* ydot) const;
  // Adds d/dy of the sources to P: the body force is linear in y (V_i rho_i f, f . V_i rho_i u_i),
  // S(x, t) does not depend on y.
  void add_jacobian(const TermContext<Dim>& c, BlockJacobian<Dim>& P) const;
};

}  // namespace mlsale
