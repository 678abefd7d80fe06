// DiffusiveTerm (diffusive_term.hpp): the diffusive fluxes D (Eq. 1) in the pair sum of Eq. 15,
// the implicit part of the IMEX split. Its exact Jacobian: diffusive_jacobian.cpp.
//
//   D^a = (0, tau^{ab}, k dT/dx_a + tau^{ab} u_b),
//   tau = mu (grad u + grad u^T) + (mu_v - 2/3 mu)(div u) I,   k = mu c_p / Pr.
//
// The total flux is F = F_w - D (§3), so D enters the pair sum of Eq. 15 with the same areas as
// the advective flux: with G_ij -> G_ij - D_ij and F_i -> F_w,i - D_i,
//   d(V_i U_i)/dt += sum_j [D_ij - D_i] . A_ij      (flux = g_minus_fi)
//   d(V_i U_i)/dt += sum_j D_ij . A_ij              (flux = g)
// Gradients of w = (u, T) by the scheme's strategy, grad w_i = sum_j (w_j - w_i) g_ij (Eq. 97).
// Interface value D_ij (docs/viscous.md):
//   average: D_ij = 1/2 (D(w_i, grad w_i) + D(w_j, grad w_j))
//   compact: D_ij = D(w_ij, grad w_ij), w_ij = 1/2 (w_i + w_j),
//            grad w_ij = gbar + [(w_j - w_i)/r - gbar . e] e,  gbar = 1/2 (grad w_i + grad w_j),
//            e = (x_j - x_i)/r: the two-point difference replaces the averaged gradient along
//            the pair direction, which couples neighbours directly (no odd-even decoupling).
// Walls (no-slip, boundary_term.cpp convention): at each boundary quadrature point x_q the
// interior state and gradient come from MLS (bq_value, bq_grad); the wall value w_b (wall
// velocity; wall temperature if isothermal, the interior value if adiabatic) enters through a
// penalty on the normal derivative, grad w_b = grad w(x_q) + 2 (w_b - w(x_q))/dx_q n, the
// two-point difference over half a spacing. Adiabatic walls carry no heat flux (k dT/dn = 0).
//
#include <algorithm>
#include <cmath>
#include <limits>

#include "semidiscrete/diffusive_flux.hpp"
#include "semidiscrete/diffusive_term.hpp"
#include "semidiscrete/diffusive_term_batch.hpp"

namespace mlsale {

using detail::coefficients;
using detail::compact_interface;
using detail::diffusive_flux;
using detail::viscosity;
using detail::wall_values;

template <int Dim>
DiffusiveTerm<Dim>::DiffusiveTerm(const Geometry<Dim>& geom, Index n) {
  wv_.setZero(nw, n);
  wgrad_.setZero(nw * Dim, n);
  self_coef_.setZero(Dim, n);
  const auto& nl = geom.neighbors();
  const auto& vg = geom.viscous_grad();
  for (Index i = 0; i < n; ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      if (nl.neighbor(k) != i) self_coef_.col(i) -= vg.col(k);
}

template <int Dim>
void DiffusiveTerm<Dim>::prepare(const TermContext<Dim>& c, const Real* y) {
  const Real cv = c.physics.gas.cv();
  const auto& nl = c.geom.neighbors();
  const auto& vg = c.geom.viscous_grad();
  const StateLayout<Dim>& L = c.layout;
  const Index n = L.n;
  for (Index i = 0; i < n; ++i) {
    Real u[Dim];
    wv_(Dim, i) = temperature_of_conserved<Dim>(y + L.conserved(i), cv, u);
    for (int b = 0; b < Dim; ++b) wv_(b, i) = u[b];
  }
  if (batched_kernels)
    return detail::viscous_gradients<Dim>(nl, vg.data(), wv_.data(), wgrad_.data(), n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Eigen::Matrix<Real, nw * Dim, 1> g = Eigen::Matrix<Real, nw * Dim, 1>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      for (int v = 0; v < nw; ++v)
        for (int a = 0; a < Dim; ++a) g[v * Dim + a] += (wv_(v, j) - wv_(v, i)) * vg(a, k);
    }
    wgrad_.col(i) = g;
  }
}

template <int Dim>
void DiffusiveTerm<Dim>::add(const TermContext<Dim>& c, Real* ydot) const {
  add_pairs(c, ydot);
  add_walls(c, ydot);
}

template <int Dim>
void DiffusiveTerm<Dim>::add_pairs(const TermContext<Dim>& c, Real* ydot) const {
  const Geometry<Dim>& geom = c.geom;
  const SchemeSettings& scheme = c.scheme;
  const Index n = c.layout.n;
  const auto& nl = geom.neighbors();
  const Box<Dim>& box = geom.box();
  const auto vc = coefficients<Dim>(c.physics);
  const bool minus_fi = scheme.flux == FluxForm::g_minus_fi;
  const bool compact = scheme.viscous_flux == ViscousFlux::compact;
  // Both interface values are symmetric in (i, j), D_ij = D_ji, bit for bit (the compact jump
  // flips sign with e). With antisymmetric areas A_ji = -A_ij exactly (Eq. 81), so the pair
  // term D_ij . A_ij is computed once, for j > i, and read with the opposite sign by (j, i):
  // half the flux evaluations, the same sums in the same order as a loop over all pairs.
  const bool halve = scheme.area != AreaForm::collocation;
  using Flux = Eigen::Matrix<Real, nvar * Dim, 1>;
  auto dot = [](const auto& D, const Vec<Dim>& A) {
    State r = State::Zero();
    for (int v = 0; v < nvar; ++v)
      for (int a = 0; a < Dim; ++a) r[v] += D[v * Dim + a] * A[a];
    return r;
  };
  if (dflux_.cols() != n) dflux_.resize(nvar * Dim, n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    diffusive_flux<Dim, Real>(wv_.col(i).data(), wgrad_.col(i).data(), vc, true,
                              dflux_.col(i).data());
  if (halve && batched_kernels) {  // the pair table and its batched kernel (same bits)
    if (!table_) table_ = std::make_shared<detail::DiffusivePairTable<Dim>>();
    detail::update_pair_table(*table_, geom, c.particles, n);
    detail::add_pairs_table(*table_, vc, compact, minus_fi, wv_.data(), wgrad_.data(),
                            dflux_.data(), c.layout, ydot);
    return;
  }
  auto interface_flux = [&](Index i, Index j) {
    Flux Dij;
    if (!compact) {
      Dij = 0.5 * (dflux_.col(i) + dflux_.col(j));
      return Dij;
    }
    const auto f = compact_interface<Dim>(box, c.particles.x, wv_, wgrad_, i, j);
    diffusive_flux<Dim, Real>(f.w.data(), f.G.data(), vc, true, Dij.data());
    return Dij;
  };
  if (halve) {
    if (pair_dflux_.cols() != nl.pairs()) pair_dflux_.resize(nvar, nl.pairs());
#pragma omp parallel for schedule(dynamic, 64)
    for (Index i = 0; i < n; ++i)
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        if (j > i) pair_dflux_.col(k) = dot(interface_flux(i, j), geom.viscous_area(k));
      }
  }
  const StateLayout<Dim>& L = c.layout;
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n; ++i) {
    State rhs = State::Zero();
    Vec<Dim> A_sum = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = geom.viscous_area(k);
      A_sum += A;
      if (!halve)
        rhs += dot(interface_flux(i, j), A);
      else if (j > i)
        rhs += pair_dflux_.col(k);
      else
        rhs -= pair_dflux_.col(nl.reverse(k));
    }
    if (minus_fi) rhs -= dot(dflux_.col(i), A_sum);
    for (int v = 0; v < nvar; ++v) ydot[L.conserved(i, v)] += rhs[v];
  }
}

template <int Dim>
void DiffusiveTerm<Dim>::add_walls(const TermContext<Dim>& c, Real* ydot) const {
  const Geometry<Dim>& geom = c.geom;
  const Boundary<Dim>& b = geom.boundary();
  if (b.empty()) return;
  const auto vc = coefficients<Dim>(c.physics);
  const bool minus_fi = c.scheme.flux == FluxForm::g_minus_fi;
  const StateLayout<Dim>& L = c.layout;
  using Flux = Eigen::Matrix<Real, nvar * Dim, 1>;
  // Serial over quadrature points (few, and scattering to several particles each).
  for (Index q = 0; q < b.size(); ++q) {
    const BoundaryCondition<Dim>& bc = b.conditions[b.condition[q]];
    if (bc.type != BoundaryType::no_slip_wall) continue;
    const Vec<Dim> n = b.normal[q];
    Eigen::Matrix<Real, nw, 1> wq;
    Eigen::Matrix<Real, nw * Dim, 1> G;
    wall_values<Dim>(geom, wv_, q, wq, G);
    const bool iso = bc.temperature > 0;
    Eigen::Matrix<Real, nw, 1> wb = wq;
    wb.template head<Dim>() = b.velocity_at(q);
    if (iso) wb[Dim] = bc.temperature;
    const Real pen = detail::wall_penalty(c.scheme, b.h[q]);
    for (int v = 0; v < nw; ++v)
      for (int d = 0; d < Dim; ++d) G[v * Dim + d] += pen * (wb[v] - wq[v]) * n[d];
    Flux Db;
    diffusive_flux<Dim, Real>(wb.data(), G.data(), vc, iso, Db.data());
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a) {
      const Index j = geom.bq_particle(a);
      const Real wN = b.weight[q] * geom.bq_viscous_spread(a);
      Flux F = Db;
      if (minus_fi) {
        Flux Dj;
        diffusive_flux<Dim, Real>(wv_.col(j).data(), wgrad_.col(j).data(), vc, true, Dj.data());
        F -= Dj;
      }
      for (int v = 0; v < nvar; ++v) {
        Real s = 0;
        for (int d = 0; d < Dim; ++d) s += F[v * Dim + d] * n[d];
        ydot[L.conserved(j, v)] += wN * s;
      }
    }
  }
}

template <int Dim>
Real DiffusiveTerm<Dim>::particle_stable_dt(const TermContext<Dim>& c, const Real* y,
                                            Index i) const {
  const FlowPhysics<Dim>& phys = c.physics;
  const auto vc = coefficients<Dim>(phys);
  const Real factor = std::max(4.0 / 3.0 + phys.bulk_ratio, phys.gas.gamma / phys.prandtl);
  const Real cv = phys.gas.cv();
  const StateLayout<Dim>& L = c.layout;
  const Eigen::VectorXd& volume = c.particles.volume;
  const Real T = temperature_of_conserved<Dim>(y + L.conserved(i), cv);
  if (!(T > 0)) return std::numeric_limits<Real>::infinity();  // check_state reports it
  const Real rho = y[L.conserved(i)] / volume[i];
  const Real nu = factor * viscosity<Real, Dim>(T, vc) / rho;
  return viscous_dt_coefficient * std::pow(volume[i], 2.0 / Dim) / nu;
}

template <int Dim>
Real DiffusiveTerm<Dim>::stable_dt(const TermContext<Dim>& c, const Real* y) const {
  // min over particles; an inadmissible particle gives +inf, which leaves the minimum as it is
  Real dt = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < c.layout.n; ++i) dt = std::min(dt, particle_stable_dt(c, y, i));
  return dt;
}

#define MLSALE_INSTANTIATE(D)                                                                   \
  template DiffusiveTerm<D>::DiffusiveTerm(const Geometry<D>&, Index);                          \
  template void DiffusiveTerm<D>::prepare(const TermContext<D>&, const Real*);                  \
  template void DiffusiveTerm<D>::add(const TermContext<D>&, Real*) const;                      \
  template void DiffusiveTerm<D>::add_pairs(const TermContext<D>&, Real*) const;                \
  template void DiffusiveTerm<D>::add_walls(const TermContext<D>&, Real*) const;                \
  template Real DiffusiveTerm<D>::stable_dt(const TermContext<D>&, const Real*) const;          \
  template Real DiffusiveTerm<D>::particle_stable_dt(const TermContext<D>&, const Real*, Index) \
      const;
MLSALE_INSTANTIATE(2)
MLSALE_INSTANTIATE(3)
#undef MLSALE_INSTANTIATE

}  // namespace mlsale
