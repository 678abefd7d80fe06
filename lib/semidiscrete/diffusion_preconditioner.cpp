// DiffusionPreconditioner (diffusion_preconditioner.hpp): preconditioner for GMRES solves of (I -
// gamma J) z = r, J = d f_I / d y (issue 4: precondition with a much cheaper matrix than the exact
// two-ring 4x4-block Jacobian).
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
#include "semidiscrete/diffusion_preconditioner.hpp"
#include "semidiscrete/viscous_law.hpp"

namespace mlsale {

namespace {
constexpr Real kPruneRadius = 1.8;  // in local particle spacings
}  // namespace

template <int Dim>
bool DiffusionPreconditioner<Dim>::keeps(const TermContext<Dim>& c, Index i, Index j,
                                         Real r) const {
  const Eigen::VectorXd& h = c.particles.h;
  return r <= kPruneRadius * 0.5 * (h[i] + h[j]) / c.scheme.effective_h_over_dx();
}

template <int Dim>
void DiffusionPreconditioner<Dim>::build_pattern(const TermContext<Dim>& c) {
  const Geometry<Dim>& geom = c.geom;
  const Index n = c.layout.n;
  const auto& nl = geom.neighbors();
  const Boundary<Dim>& b = geom.boundary();
  const auto& x = c.particles.x;
  std::vector<std::vector<Index>> cols(static_cast<std::size_t>(n));
  const Box<Dim>& box = geom.box();
  for (Index i = 0; i < n; ++i) {
    cols[i].push_back(i);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (keeps(c, i, j, box.displacement(x.col(i), x.col(j)).norm())) cols[i].push_back(j);
    }
  }
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a)
      for (Index a2 = geom.bq_begin(q); a2 < geom.bq_end(q); ++a2)
        cols[geom.bq_particle(a)].push_back(geom.bq_particle(a2));
  }
  prec_ = csr_pattern(cols, n);
  diag_.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) diag_[i] = prec_.find(i, i);
  if (chol_) chol_->reset_pattern();
  if (lu_) lu_->reset_pattern();
  neighbor_builds_ = geom.neighbor_builds();
}

template <int Dim>
void DiffusionPreconditioner<Dim>::setup(const TermContext<Dim>& c, const Real* y, Real gamma) {
  const Geometry<Dim>& geom = c.geom;
  if (neighbor_builds_ != geom.neighbor_builds()) build_pattern(c);
  const StateLayout<Dim>& L = c.layout;
  const Index n = L.n;
  const auto& nl = geom.neighbors();
  const Box<Dim>& box = geom.box();
  const Boundary<Dim>& b = geom.boundary();
  const auto& x = c.particles.x;
  const auto vc = detail::coefficients<Dim>(c.physics);
  const Real cv = c.physics.gas.cv();
  // Temperatures only for a temperature-dependent viscosity.
  auto temperature = [&](Index i) { return temperature_of_conserved<Dim>(y + L.conserved(i), cv); };
  auto mu_at = [&](Real T) { return vc.sutherland ? detail::viscosity<Real, Dim>(T, vc) : vc.mu; };
  mass_.resize(static_cast<std::size_t>(n));
  std::vector<Real>& val = prec_.val;
  std::fill(val.begin(), val.end(), 0.0);
  // A pair is kept where it is within the pruning radius now and has a slot in the pattern
  // (built at the last neighbour build: a moving cloud may bring a pair inside the radius before
  // the next one, and the wall couplings put longer pairs into the pattern that stay pruned).
  auto kept_slot = [&](Index i, Index j, Real r) -> Index {
    return keeps(c, i, j, r) ? prec_.find(i, j) : -1;
  };
  std::vector<Real> scale(static_cast<std::size_t>(n));  // per-row scaling of the kept pairs
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n; ++i) {
    const Real Ti = vc.sutherland ? temperature(i) : 0;
    Real all = 0, kept = 0;  // sum_j K_ij r_ij^2 over all and over the kept pairs
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> dx = box.displacement(x.col(i), x.col(j));
      const Real mu = vc.sutherland ? mu_at(0.5 * (Ti + temperature(j))) : vc.mu;
      const Real Kr2 = mu * dx.dot(geom.viscous_area(k));
      all += Kr2;
      if (kept_slot(i, j, dx.norm()) >= 0) kept += Kr2;
    }
    scale[i] = kept > 0 && all > 0 ? all / kept : 1.0;
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n; ++i) {
    const Real Ti = vc.sutherland ? temperature(i) : 0;
    Real diag = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      // Same pair direction as the compact flux (DiffusiveTerm::add_pairs).
      const Vec<Dim> dx = box.displacement(x.col(i), x.col(j));
      const Real r = dx.norm();
      const Index at = kept_slot(i, j, r);
      if (at < 0) continue;
      const Real mu = vc.sutherland ? mu_at(0.5 * (Ti + temperature(j))) : vc.mu;
      const Real K = std::sqrt(scale[i] * scale[j]) * mu * dx.dot(geom.viscous_area(k)) / (r * r);
      val[at] -= gamma * K;
      diag += gamma * K;
    }
    mass_[i] = y[L.conserved(i)];
    val[diag_[i]] += mass_[i] + diag;
  }
  // The wall penalty (viscous_law.hpp) with its scale multiplied in before the division by h_q.
  const Real pen_scale = detail::wall_penalty_scale(c.scheme);
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    // One viscosity per point (at the interpolated temperature) keeps S symmetric.
    Real Tq = 0;
    if (vc.sutherland)
      for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a)
        Tq += geom.bq_value(a) * temperature(geom.bq_particle(a));
    const Real coef = gamma * b.weight[q] * mu_at(Tq) * pen_scale / b.h[q];  // pen = 2 / dx_q
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a) {
      const Index j = geom.bq_particle(a);
      for (Index a2 = geom.bq_begin(q); a2 < geom.bq_end(q); ++a2) {
        const Index k = geom.bq_particle(a2);
        val[prec_.find(j, k)] += coef * (geom.bq_value(a) * geom.bq_value(a2));
      }
    }
  }
  // S is symmetric (K_ij = K_ji: antisymmetric areas and pair directions; symmetric wall
  // terms) and positive definite for regular clouds: Cholesky is the cheaper factorisation
  // (bench/bench_implicit.cpp, docs/performance.md). Strong disorder can make some e_ij . A_ij
  // negative and S indefinite; then KLU's LU takes over for the rest of the run.
  if (!use_lu_) {
    if (!chol_) chol_ = std::make_unique<SparseCholesky>();
    try {
      chol_->factor(prec_);
      return;
    } catch (const NumericalError&) {
      use_lu_ = true;
      chol_.reset();
    }
  }
  if (!lu_) lu_ = std::make_unique<SparseLu>();
  lu_->factor(prec_);
}

template <int Dim>
long DiffusionPreconditioner<Dim>::factor_nnz() const {
  if (chol_ && chol_->factored()) return chol_->factor_nnz();
  if (lu_ && lu_->factored()) return lu_->lu_nnz();
  return 0;
}

template <int Dim>
void DiffusionPreconditioner<Dim>::solve(const StateLayout<Dim>& L, const Real* r, Real* z) {
  const bool chol = chol_ && chol_->factored();
  if (!chol && !(lu_ && lu_->factored()))
    throw Error("preconditioner_solve called before preconditioner_setup");
  const Index n = L.n;
  constexpr int nrhs = nvar - 1;
  rhs_.resize(static_cast<std::size_t>(n) * nrhs);
  for (Index i = 0; i < n; ++i)
    for (int v = 1; v < nvar; ++v) rhs_[(v - 1) * n + i] = r[L.conserved(i, v)];
  if (chol)
    chol_->solve(rhs_.data(), nrhs);
  else
    lu_->solve(rhs_.data(), nrhs);
  for (Index i = 0; i < n; ++i) {
    z[L.conserved(i)] = r[L.conserved(i)];
    for (int v = 1; v < nvar; ++v) z[L.conserved(i, v)] = mass_[i] * rhs_[(v - 1) * n + i];
  }
  // Positions and volumes of a moving cloud have no implicit part.
  for (Index k = L.conserved_size(); k < L.size(); ++k) z[k] = r[k];
}

template class DiffusionPreconditioner<2>;
template class DiffusionPreconditioner<3>;

}  // namespace mlsale
