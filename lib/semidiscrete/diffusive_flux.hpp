#pragma once
// The pointwise pieces of the diffusive flux (Eq. 1) that DiffusiveTerm's right-hand side
// (diffusive_term.cpp) and its exact Jacobian (diffusive_jacobian.cpp) share: D(w, grad w) as a
// template on the scalar type (Real, or Eigen's AutoDiffScalar for the Jacobian), the MLS value and
// gradient of w = (u, T) at a wall quadrature point, and the compact interface value
// (docs/viscous.md). Internal to lib/semidiscrete.
#include "semidiscrete/geometry.hpp"
#include "semidiscrete/viscous_law.hpp"

namespace mlsale::detail {

// D (Eq. 1) from w = (u, T) and G = grad w (G[v * Dim + a] = d w_v / d x_a). D[v * Dim + a] is
// component v (conserved-variable index) of D^a. heat = false drops k grad T (adiabatic wall).
template <int Dim, class S>
void diffusive_flux(const S* w, const S* G, const ViscousCoefficients<Dim>& c, bool heat, S* D) {
  constexpr int nvar = Dim + 2;
  const S mu = viscosity<S, Dim>(w[Dim], c);
  const S lambda = mu * S(c.bulk_ratio - 2.0 / 3.0);
  S div(0.0);
  for (int a = 0; a < Dim; ++a) div = div + G[a * Dim + a];
  for (int a = 0; a < Dim; ++a) {
    D[0 * Dim + a] = S(0.0);
    S work(0.0);
    for (int b = 0; b < Dim; ++b) {
      // tau^{ab} = mu (du_b/dx_a + du_a/dx_b) + lambda div u delta_ab
      S tau = mu * (G[b * Dim + a] + G[a * Dim + b]);
      if (a == b) tau = tau + lambda * div;
      D[(1 + b) * Dim + a] = tau;
      work = work + tau * w[b];
    }
    D[(nvar - 1) * Dim + a] = heat ? S(work + S(c.cp_over_pr) * mu * G[Dim * Dim + a]) : work;
  }
}

// MLS value and gradient of (u, T) at boundary quadrature point q: w_q = sum_j N_j(x_q) w_j and
// G = sum_j w_j grad N_j(x_q), gradients stored per variable (G[v Dim + d] = d w_v / d x_d).
template <int Dim>
void wall_values(const Geometry<Dim>& geom, const Eigen::Matrix<Real, Dim + 1, Eigen::Dynamic>& wv,
                 Index q, Eigen::Matrix<Real, Dim + 1, 1>& wq,
                 Eigen::Matrix<Real, (Dim + 1) * Dim, 1>& G) {
  constexpr int nw = Dim + 1;
  wq.setZero();
  G.setZero();
  for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a) {
    const Index j = geom.bq_particle(a);
    wq += geom.bq_viscous_value(a) * wv.col(j);
    const Vec<Dim> g = geom.bq_viscous_grad(a);
    for (int v = 0; v < nw; ++v)
      for (int d = 0; d < Dim; ++d) G[v * Dim + d] += wv(v, j) * g[d];
  }
}

// Compact interface value (docs/viscous.md): w_ij = 1/2 (w_i + w_j) and the averaged gradient
// with its component along e = (x_j - x_i)/r replaced by the two-point difference. Symmetric in
// (i, j) bit for bit: e and the jump both flip sign.
template <int Dim>
struct CompactInterface {
  Eigen::Matrix<Real, Dim + 1, 1> w;
  Eigen::Matrix<Real, (Dim + 1) * Dim, 1> G;
  Vec<Dim> e;
  Real r;
};
template <int Dim>
CompactInterface<Dim> compact_interface(
    const Box<Dim>& box, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
    const Eigen::Matrix<Real, Dim + 1, Eigen::Dynamic>& wv,
    const Eigen::Matrix<Real, (Dim + 1) * Dim, Eigen::Dynamic>& wg, Index i, Index j) {
  constexpr int nw = Dim + 1;
  CompactInterface<Dim> f;
  const Vec<Dim> dx = box.displacement(x.col(i), x.col(j));
  f.r = dx.norm();
  f.e = dx / f.r;
  f.w = 0.5 * (wv.col(i) + wv.col(j));
  f.G = 0.5 * (wg.col(i) + wg.col(j));
  for (int v = 0; v < nw; ++v) {
    Real ge = 0;
    for (int a = 0; a < Dim; ++a) ge += f.G[v * Dim + a] * f.e[a];
    const Real jump = (wv(v, j) - wv(v, i)) / f.r - ge;
    for (int a = 0; a < Dim; ++a) f.G[v * Dim + a] += jump * f.e[a];
  }
  return f;
}

}  // namespace mlsale::detail
