#pragma once
// BoundaryTerm: the weak boundary fluxes of Eq. 13's boundary integral at the Gauss points of
// the boundary segments, d(V_i U_i)/dt -= sum_q w_q N_i(x_q) (G_b(x_q) - F_w(U_i) . n_q).
// boundary_term.cpp. (The viscous wall flux is DiffusiveTerm's, the boundary part of Eq. 20
// MotionTerm's.) The Jacobian of the term (the steady preconditioner's): advective_jacobian.cpp.
#include "riemann/riemann.hpp"
#include "semidiscrete/block_jacobian.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class BoundaryTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using Model = Euler<Dim>;
  using State = typename Model::State;
  using Prim = Eigen::Matrix<Real, nvar, 1>;

  explicit BoundaryTerm(const SchemeSettings& s) : riemann_(s.riemann) {}

  // The boundary term into the V U block of ydot.
  void add(const TermContext<Dim>& c, Real* ydot) const;
  // Adds to P the Jacobian of the boundary term with respect to y on a fixed cloud (G_b
  // differentiated by forward differences in the interpolated state, the chain rule through the
  // MLS interpolation by hand). advective_jacobian.cpp.
  void add_jacobian(const TermContext<Dim>& c, BlockJacobian<Dim>& P) const;

  // G_b at quadrature point q from the interpolated interior state qb (primitive): the Riemann
  // flux between qb and the exterior state of the point's boundary condition.
  State point_flux(const Boundary<Dim>& b, Index q, const Prim& qb, const IdealGas& gas,
                   bool low_mach_walls) const;
  // The interior state at quadrature point q, sum_j N_j(x_q) q_j, into qb. Returns -1, or, where
  // that state is not admissible (an MLS overshoot), the particle of the largest N_j whose state
  // qb then is.
  static Index interpolate(const Geometry<Dim>& geom,
                           const Eigen::Matrix<Real, nvar, Eigen::Dynamic>& prim, Index q,
                           Prim& qb);

 private:
  RiemannSolver riemann_;
};

}  // namespace mlsale
