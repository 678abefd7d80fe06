// Diffusion preconditioner for GMRES solves of (I - gamma J) z = r, J = d f_I / d y (issue 4:
// precondition with a much cheaper matrix than the exact two-ring 4x4-block Jacobian).
//
// In the compact viscous flux (docs/viscous.md) the stiffest part is the two-point difference
// along each pair: for every velocity component b, sum_j mu (u_b,j - u_b,i)/r_ij (e_ij . A_ij),
// plus the wall penalty mu (2/dx_q)(u_wall - u(x_q)) at the no-slip quadrature points. With
// u_j = (V rho u)_j / (V rho)_j this is K D^{-1} acting on the momentum part of y, where
//   K_ij = mu_ij (e_ij . A_ij) / r_ij (j != i),  K_ii = -sum_j K_ij,
//   K_jk -= w_q N_j(x_q) mu (2/dx_q) N_k(x_q)  at each no-slip point q,
// and D = diag(V_i rho_i). Then I - gamma K D^{-1} = (D - gamma K) D^{-1}, so
//   z = D S^{-1} r,  S = D - gamma K:
// one scalar one-ring matrix, factored once per setup (Cholesky: S is symmetric) and applied to
// every momentum component.
// The energy rows use the same S: their true diffusivity is gamma/Pr (thermal) instead of 1
// (transverse momentum) and the longitudinal momentum one 4/3 + mu_v/mu, so the preconditioned
// spectrum stays within a factor of about 2 of 1, which GMRES absorbs in a few iterations; the
// off-diagonal blocks (energy on momentum through u . tau and T(u)) are left to GMRES too.
// Mass rows have no diffusive flux: the identity.
//
// S keeps only the pairs closer than kPruneRadius local spacings (dx = h / h_over_dx): on a
// lattice the 8 nearest of the ~20 neighbours in the MLS support. Each row's dropped pairs are
// made up for by scaling its kept K_ij so that sum_j K_ij r_ij^2 (the diffusion strength, the
// trace of the second moment) is that of the full row; K_ij is scaled by sqrt(s_i s_j), which
// keeps S symmetric. On lattices the kept set is symmetric, so K stays a consistent Laplacian.
// Measured on Taylor-Green, Re 1, 64^2, IMEX rtol 1e-4 (GMRES iterations, setup and solve CPU s,
// with the supernodal factor of the time; the simplicial one then cut the setup to 0.056 s):
//   full support (21 nnz/row, Cholesky factor 694k): 85, 0.32, 0.17
//   radius 1.8 dx (9 nnz/row, factor 158k):           85, 0.11, 0.055
// and with jitter 0.3: full 206, 0.47, 0.30; radius 1.8: 204, 0.22, 0.13; radius 1.5: 237;
// radius 1.1 (nearest only): 615. The GMRES iterations are what the long pairs were worth.
#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "semidiscrete/operator.hpp"
#include "semidiscrete/viscous_law.hpp"

namespace mlsale {

namespace {
constexpr Real kPruneRadius = 1.8;  // in local particle spacings
}  // namespace

template <int Dim>
bool SemiDiscreteOperator<Dim>::preconditioner_keeps(Index i, Index j, Real r) const {
  return r <= kPruneRadius * 0.5 * (p_.h[i] + p_.h[j]) / scheme_.effective_h_over_dx();
}

template <int Dim>
void SemiDiscreteOperator<Dim>::build_preconditioner_pattern() {
  const auto& nl = geom_.neighbors();
  const Boundary<Dim>& b = geom_.boundary();
  std::vector<std::vector<Index>> cols(static_cast<std::size_t>(n_));
  const Box<Dim>& box = geom_.box();
  for (Index i = 0; i < n_; ++i) {
    cols[i].push_back(i);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (preconditioner_keeps(i, j, box.displacement(p_.x.col(i), p_.x.col(j)).norm()))
        cols[i].push_back(j);
    }
  }
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a)
      for (Index a2 = geom_.bq_begin(q); a2 < geom_.bq_end(q); ++a2)
        cols[geom_.bq_particle(a)].push_back(geom_.bq_particle(a2));
  }
  prec_.rows = prec_.cols = n_;
  prec_.row_ptr.assign(static_cast<std::size_t>(n_ + 1), 0);
  prec_.col.clear();
  prec_diag_.assign(static_cast<std::size_t>(n_), 0);
  for (Index i = 0; i < n_; ++i) {
    auto& c = cols[i];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    prec_diag_[i] =
        prec_.row_ptr[i] + static_cast<Index>(std::lower_bound(c.begin(), c.end(), i) - c.begin());
    prec_.col.insert(prec_.col.end(), c.begin(), c.end());
    prec_.row_ptr[i + 1] = static_cast<Index>(prec_.col.size());
  }
  prec_.val.assign(prec_.col.size(), 0.0);
  if (prec_chol_) prec_chol_->reset_pattern();
  if (prec_lu_) prec_lu_->reset_pattern();
  prec_neighbor_builds_ = geom_.neighbor_builds();
}

template <int Dim>
void SemiDiscreteOperator<Dim>::preconditioner_setup(Real, const Real* y, Real gamma) {
  if (!viscous_) throw Error("preconditioner_setup: the operator has no implicit part (mu = 0)");
  if (moving_) sync_geometry(y);
  if (prec_neighbor_builds_ != geom_.neighbor_builds()) build_preconditioner_pattern();
  const auto& nl = geom_.neighbors();
  const Box<Dim>& box = geom_.box();
  const Boundary<Dim>& b = geom_.boundary();
  const auto c = detail::coefficients<Dim>(phys_);
  const Real cv = phys_.gas.cv();
  // Temperatures only for a temperature-dependent viscosity.
  auto temperature = [&](Index i) {
    const Real r = y[i * nvar];
    Real ke = 0;
    for (int d = 0; d < Dim; ++d) ke += 0.5 * std::pow(y[i * nvar + 1 + d] / r, 2);
    return (y[i * nvar + nvar - 1] / r - ke) / cv;
  };
  auto mu_at = [&](Real T) { return c.sutherland ? detail::viscosity<Real, Dim>(T, c) : c.mu; };
  prec_mass_.resize(static_cast<std::size_t>(n_));
  std::vector<Real>& val = prec_.val;
  std::fill(val.begin(), val.end(), 0.0);
  // A pair is kept where it is within the pruning radius now and has a slot in the pattern
  // (built at the last neighbour build: a moving cloud may bring a pair inside the radius before
  // the next one, and the wall couplings put longer pairs into the pattern that stay pruned).
  auto kept_slot = [&](Index i, Index j, Real r) -> Index {
    if (!preconditioner_keeps(i, j, r)) return -1;
    const auto b = prec_.col.begin() + prec_.row_ptr[i],
               e = prec_.col.begin() + prec_.row_ptr[i + 1];
    const auto it = std::lower_bound(b, e, j);
    return it != e && *it == j ? static_cast<Index>(it - prec_.col.begin()) : -1;
  };
  std::vector<Real> scale(static_cast<std::size_t>(n_));  // per-row scaling of the kept pairs
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n_; ++i) {
    const Real Ti = c.sutherland ? temperature(i) : 0;
    Real all = 0, kept = 0;  // sum_j K_ij r_ij^2 over all and over the kept pairs
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> dx = box.displacement(p_.x.col(i), p_.x.col(j));
      const Real mu = c.sutherland ? mu_at(0.5 * (Ti + temperature(j))) : c.mu;
      const Real Kr2 = mu * dx.dot(geom_.viscous_area(k));
      all += Kr2;
      if (kept_slot(i, j, dx.norm()) >= 0) kept += Kr2;
    }
    scale[i] = kept > 0 && all > 0 ? all / kept : 1.0;
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n_; ++i) {
    const Real Ti = c.sutherland ? temperature(i) : 0;
    Real diag = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      // Same pair direction as the compact flux (add_diffusive_fluxes).
      const Vec<Dim> dx = box.displacement(p_.x.col(i), p_.x.col(j));
      const Real r = dx.norm();
      const Index at = kept_slot(i, j, r);
      if (at < 0) continue;
      const Real mu = c.sutherland ? mu_at(0.5 * (Ti + temperature(j))) : c.mu;
      const Real K = std::sqrt(scale[i] * scale[j]) * mu * dx.dot(geom_.viscous_area(k)) / (r * r);
      val[at] -= gamma * K;
      diag += gamma * K;
    }
    prec_mass_[i] = y[i * nvar];
    val[prec_diag_[i]] += prec_mass_[i] + diag;
  }
  const Real pen_scale = 2 * scheme_.effective_h_over_dx();
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    // One viscosity per point (at the interpolated temperature) keeps S symmetric.
    Real Tq = 0;
    if (c.sutherland)
      for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a)
        Tq += geom_.bq_value(a) * temperature(geom_.bq_particle(a));
    const Real coef = gamma * b.weight[q] * mu_at(Tq) * pen_scale / b.h[q];  // pen = 2 / dx_q
    for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a) {
      const Index j = geom_.bq_particle(a);
      const Index row0 = prec_.row_ptr[j], row1 = prec_.row_ptr[j + 1];
      for (Index a2 = geom_.bq_begin(q); a2 < geom_.bq_end(q); ++a2) {
        const Index k = geom_.bq_particle(a2);
        const auto it = std::lower_bound(prec_.col.begin() + row0, prec_.col.begin() + row1, k);
        val[it - prec_.col.begin()] += coef * (geom_.bq_value(a) * geom_.bq_value(a2));
      }
    }
  }
  // S is symmetric (K_ij = K_ji: antisymmetric areas and pair directions; symmetric wall
  // terms) and positive definite for regular clouds: Cholesky is the cheaper factorisation
  // (bench/bench_implicit.cpp, docs/performance.md). Strong disorder can make some e_ij . A_ij
  // negative and S indefinite; then KLU's LU takes over for the rest of the run.
  if (!prec_use_lu_) {
    if (!prec_chol_) prec_chol_ = std::make_unique<SparseCholesky>();
    try {
      prec_chol_->factor(prec_);
      return;
    } catch (const NumericalError&) {
      prec_use_lu_ = true;
      prec_chol_.reset();
    }
  }
  if (!prec_lu_) prec_lu_ = std::make_unique<SparseLu>();
  prec_lu_->factor(prec_);
}

template <int Dim>
long SemiDiscreteOperator<Dim>::preconditioner_factor_nnz() const {
  if (prec_chol_ && prec_chol_->factored()) return prec_chol_->factor_nnz();
  if (prec_lu_ && prec_lu_->factored()) return prec_lu_->lu_nnz();
  return 0;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::preconditioner_solve(const Real* r, Real* z) {
  const bool chol = prec_chol_ && prec_chol_->factored();
  if (!chol && !(prec_lu_ && prec_lu_->factored()))
    throw Error("preconditioner_solve called before preconditioner_setup");
  constexpr int nrhs = nvar - 1;
  prec_rhs_.resize(static_cast<std::size_t>(n_) * nrhs);
  for (Index i = 0; i < n_; ++i)
    for (int v = 1; v < nvar; ++v) prec_rhs_[(v - 1) * n_ + i] = r[i * nvar + v];
  if (chol)
    prec_chol_->solve(prec_rhs_.data(), nrhs);
  else
    prec_lu_->solve(prec_rhs_.data(), nrhs);
  for (Index i = 0; i < n_; ++i) {
    z[i * nvar] = r[i * nvar];
    for (int v = 1; v < nvar; ++v) z[i * nvar + v] = prec_mass_[i] * prec_rhs_[(v - 1) * n_ + i];
  }
  // Positions and volumes of a moving cloud have no implicit part.
  for (Index k = n_ * nvar; k < size_; ++k) z[k] = r[k];
}

template void SemiDiscreteOperator<2>::build_preconditioner_pattern();
template void SemiDiscreteOperator<2>::preconditioner_setup(Real, const Real*, Real);
template void SemiDiscreteOperator<2>::preconditioner_solve(const Real*, Real*);
template long SemiDiscreteOperator<2>::preconditioner_factor_nnz() const;

}  // namespace mlsale
