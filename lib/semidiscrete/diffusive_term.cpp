// Diffusive fluxes D (Eq. 1): the implicit part of the IMEX split, and its exact Jacobian.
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
// Walls (no-slip, boundary_flux.cpp convention): at each boundary quadrature point x_q the
// interior state and gradient come from MLS (bq_value, bq_grad); the wall value w_b (wall
// velocity; wall temperature if isothermal, the interior value if adiabatic) enters through a
// penalty on the normal derivative, grad w_b = grad w(x_q) + 2 (w_b - w(x_q))/dx_q n, the
// two-point difference over half a spacing. Adiabatic walls carry no heat flux (k dT/dn = 0).
//
// The Jacobian is exact: D is written once as a template on the scalar type and differentiated
// by forward-mode dual numbers with respect to its (w, grad w) arguments; the chain rule through
// the linear gradient maps and through w(y) = (rho u / rho, (rho E / rho - |u|^2/2)/c_v) is
// assembled by hand below. The stencil reaches neighbours of neighbours (two-ring pattern).
#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "semidiscrete/operator.hpp"
#include "semidiscrete/viscous_law.hpp"

namespace mlsale {

using detail::coefficients;
using detail::viscosity;
using detail::ViscousCoefficients;

namespace {

// Forward-mode dual number with N derivative slots (fixed size: no heap in the pair loop).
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
using std::sqrt;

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
    D[(nvar - 1) * Dim + a] = heat ? work + S(c.cp_over_pr) * mu * G[Dim * Dim + a] : work;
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

}  // namespace

template <int Dim>
void FlowPhysics<Dim>::validate() const {
  if (!(mu >= 0) || !std::isfinite(mu)) throw ConfigError("physics: mu must be >= 0 and finite");
  if (!(prandtl > 0) || !std::isfinite(prandtl)) throw ConfigError("physics: prandtl must be > 0");
  if (!(bulk_ratio >= 0)) throw ConfigError("physics: bulk viscosity ratio must be >= 0");
  if (viscosity_law == ViscosityLaw::sutherland && (!(T_ref > 0) || !(sutherland_S >= 0)))
    throw ConfigError("physics: Sutherland law needs T_ref > 0 and S >= 0");
}

template <int Dim>
void SemiDiscreteOperator<Dim>::prepare_diffusion(const Real* y) {
  const Real cv = phys_.gas.cv();
  const auto& nl = geom_.neighbors();
  const auto& vg = geom_.viscous_grad();
  constexpr int nw = Dim + 1;
  for (Index i = 0; i < n_; ++i) {
    const Real r = y[i * nvar];
    Real ke = 0;
    for (int b = 0; b < Dim; ++b) {
      wv_(b, i) = y[i * nvar + 1 + b] / r;
      ke += 0.5 * wv_(b, i) * wv_(b, i);
    }
    wv_(Dim, i) = (y[i * nvar + nvar - 1] / r - ke) / cv;  // T = e / c_v
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i) {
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
void SemiDiscreteOperator<Dim>::add_diffusive_fluxes(Real* ydot) const {
  const auto& nl = geom_.neighbors();
  const Box<Dim>& box = geom_.box();
  const auto c = coefficients<Dim>(phys_);
  const bool minus_fi = scheme_.flux == FluxForm::g_minus_fi;
  const bool compact = scheme_.viscous_flux == ViscousFlux::compact;
  // Both interface values are symmetric in (i, j), D_ij = D_ji, bit for bit (the compact jump
  // flips sign with e). With antisymmetric areas A_ji = -A_ij exactly (Eq. 81), so the pair
  // term D_ij . A_ij is computed once, for j > i, and read with the opposite sign by (j, i):
  // half the flux evaluations, the same sums in the same order as a loop over all pairs.
  const bool halve = scheme_.area != AreaForm::collocation;
  using Flux = Eigen::Matrix<Real, nvar * Dim, 1>;
  auto dot = [](const auto& D, const Vec<Dim>& A) {
    State r = State::Zero();
    for (int v = 0; v < nvar; ++v)
      for (int a = 0; a < Dim; ++a) r[v] += D[v * Dim + a] * A[a];
    return r;
  };
  if (dflux_.cols() != n_) dflux_.resize(nvar * Dim, n_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i)
    diffusive_flux<Dim, Real>(wv_.col(i).data(), wgrad_.col(i).data(), c, true,
                              dflux_.col(i).data());
  auto interface_flux = [&](Index i, Index j) {
    Flux Dij;
    if (!compact) {
      Dij = 0.5 * (dflux_.col(i) + dflux_.col(j));
      return Dij;
    }
    const auto f = compact_interface<Dim>(box, p_.x, wv_, wgrad_, i, j);
    diffusive_flux<Dim, Real>(f.w.data(), f.G.data(), c, true, Dij.data());
    return Dij;
  };
  if (halve) {
    if (pair_dflux_.cols() != nl.pairs()) pair_dflux_.resize(nvar, nl.pairs());
#pragma omp parallel for schedule(dynamic, 64)
    for (Index i = 0; i < n_; ++i)
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        if (j > i) pair_dflux_.col(k) = dot(interface_flux(i, j), geom_.viscous_area(k));
      }
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n_; ++i) {
    State rhs = State::Zero();
    Vec<Dim> A_sum = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = geom_.viscous_area(k);
      A_sum += A;
      if (!halve)
        rhs += dot(interface_flux(i, j), A);
      else if (j > i)
        rhs += pair_dflux_.col(k);
      else
        rhs -= pair_dflux_.col(nl.reverse(k));
    }
    if (minus_fi) rhs -= dot(dflux_.col(i), A_sum);
    for (int v = 0; v < nvar; ++v) ydot[i * nvar + v] += rhs[v];
  }
}

template <int Dim>
void SemiDiscreteOperator<Dim>::add_boundary_diffusive_fluxes(Real* ydot) const {
  const Boundary<Dim>& b = geom_.boundary();
  if (b.empty()) return;
  const auto c = coefficients<Dim>(phys_);
  const bool minus_fi = scheme_.flux == FluxForm::g_minus_fi;
  constexpr int nw = Dim + 1;
  using Flux = Eigen::Matrix<Real, nvar * Dim, 1>;
  // Serial over quadrature points (few, and scattering to several particles each).
  for (Index q = 0; q < b.size(); ++q) {
    const BoundaryCondition<Dim>& bc = b.conditions[b.condition[q]];
    if (bc.type != BoundaryType::no_slip_wall) continue;
    const Vec<Dim> n = b.normal[q];
    Eigen::Matrix<Real, nw, 1> wq;
    Eigen::Matrix<Real, nw * Dim, 1> G;
    wall_values<Dim>(geom_, wv_, q, wq, G);
    const bool iso = bc.temperature > 0;
    Eigen::Matrix<Real, nw, 1> wb = wq;
    wb.template head<Dim>() = b.velocity_at(q);
    if (iso) wb[Dim] = bc.temperature;
    const Real pen = 2 * scheme_.effective_h_over_dx() / b.h[q];  // 2 / dx_q
    for (int v = 0; v < nw; ++v)
      for (int d = 0; d < Dim; ++d) G[v * Dim + d] += pen * (wb[v] - wq[v]) * n[d];
    Flux Db;
    diffusive_flux<Dim, Real>(wb.data(), G.data(), c, iso, Db.data());
    for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a) {
      const Index j = geom_.bq_particle(a);
      const Real wN = b.weight[q] * geom_.bq_value(a);
      Flux F = Db;
      if (minus_fi) {
        Flux Dj;
        diffusive_flux<Dim, Real>(wv_.col(j).data(), wgrad_.col(j).data(), c, true, Dj.data());
        F -= Dj;
      }
      for (int v = 0; v < nvar; ++v) {
        Real s = 0;
        for (int d = 0; d < Dim; ++d) s += F[v * Dim + d] * n[d];
        ydot[j * nvar + v] += wN * s;
      }
    }
  }
}

template <int Dim>
void SemiDiscreteOperator<Dim>::rhs_implicit(Real, const Real* y, Real* ydot) {
  ++counters_.rhs_implicit;
  std::fill(ydot, ydot + size_, 0.0);
  if (!viscous_) return;
  sync_geometry(y);
  prepare_diffusion(y);
  add_diffusive_fluxes(ydot);
  add_boundary_diffusive_fluxes(ydot);
}

template <int Dim>
void SemiDiscreteOperator<Dim>::build_ring() const {
  if (ring_ready_) return;
  // Two-ring of the neighbour graph (rhs_i reads grad w_j, j in N(i), which reads N(j)), plus
  // every pair of particles sharing a wall quadrature point.
  const auto& nl = geom_.neighbors();
  std::vector<std::vector<Index>> ring(static_cast<std::size_t>(n_));
  std::vector<char> mark(static_cast<std::size_t>(n_), 0);
  for (Index i = 0; i < n_; ++i) {
    auto& r = ring[i];
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      for (Index k2 = nl.begin(j); k2 < nl.end(j); ++k2) {
        const Index m = nl.neighbor(k2);
        if (!mark[m]) {
          mark[m] = 1;
          r.push_back(m);
        }
      }
    }
    for (Index m : r) mark[m] = 0;
  }
  const Boundary<Dim>& b = geom_.boundary();
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    // rhs_j reads w at every particle of the point's support, and (g - F_i form) grad w_j.
    for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a)
      for (Index a2 = geom_.bq_begin(q); a2 < geom_.bq_end(q); ++a2)
        ring[geom_.bq_particle(a)].push_back(geom_.bq_particle(a2));
  }
  ring_offsets_.assign(static_cast<std::size_t>(n_ + 1), 0);
  ring_.clear();
  for (Index i = 0; i < n_; ++i) {
    auto& r = ring[i];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    ring_.insert(ring_.end(), r.begin(), r.end());
    ring_offsets_[i + 1] = static_cast<Index>(ring_.size());
  }
  ring_ready_ = true;
}

template <int Dim>
double SemiDiscreteOperator<Dim>::estimated_direct_lu_nnz() const {
  if (!viscous_) throw Error("estimated_direct_lu_nnz: the operator has no implicit part");
  if (pattern_ready_) return OdeSystem::estimated_direct_lu_nnz();
  // The Jacobian is the two-ring graph with a dense (nvar-1) x nvar block per edge, plus the
  // mass rows' diagonal. KLU's block triangular form splits the mass unknowns off (their rows
  // hold only the diagonal), leaving their columns as off-diagonal entries, and AMD on a graph
  // of dense b x b blocks fills b^2 times the scalar graph's factors. So the analysis runs on
  // the scalar graph, nvar^2 times smaller. Against the full analysis, on the cases of
  // docs/viscous.md: within 2 % (tests/test_preconditioner.cpp).
  // Asked twice per auto run (the method choice, then the linear solver choice): the ring is
  // built once for the operator's (fixed) cloud, and so is its estimate.
  if (lu_estimate_ >= 0) return lu_estimate_;
  build_ring();
  CsrMatrix G;
  G.rows = G.cols = n_;
  G.row_ptr.assign(ring_offsets_.begin(), ring_offsets_.end());
  G.col = ring_;
  G.val.assign(ring_.size(), 0.0);
  SparseLu probe;
  probe.analyse(G);
  constexpr double b = nvar - 1;
  lu_estimate_ = b * b * probe.estimated_lu_nnz() + b * static_cast<double>(ring_.size()) +
                 static_cast<double>(n_);
  return lu_estimate_;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::build_jacobian_pattern() const {
  if (pattern_ready_) return;
  // Mass rows have no diffusive flux: only their diagonal is stored (written as an explicit
  // zero).
  build_ring();
  CsrMatrix& P = pattern_;
  P.rows = P.cols = n_ * nvar;
  P.row_ptr.assign(static_cast<std::size_t>(P.rows + 1), 0);
  P.col.clear();
  for (Index i = 0; i < n_; ++i) {
    for (int v = 0; v < nvar; ++v) {
      const Index row = i * nvar + v;
      if (v == 0) {
        P.col.push_back(row);
      } else {
        for (Index s = ring_offsets_[i]; s < ring_offsets_[i + 1]; ++s)
          for (int u = 0; u < nvar; ++u) P.col.push_back(ring_[s] * nvar + u);
      }
      P.row_ptr[row + 1] = static_cast<Index>(P.col.size());
    }
  }
  P.val.assign(P.col.size(), 0.0);
  ++counters_.pattern_builds;
  pattern_ready_ = true;
}

template <int Dim>
const CsrMatrix& SemiDiscreteOperator<Dim>::jacobian_pattern() const {
  if (!viscous_) throw Error("jacobian_pattern: the operator has no implicit part (mu = 0)");
  build_jacobian_pattern();
  return pattern_;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::jacobian_implicit(Real, const Real* y, CsrMatrix& J) {
  if (!viscous_) throw Error("jacobian_implicit: the operator has no implicit part (mu = 0)");
  if (moving_) throw Error("jacobian_implicit: not available on a moving cloud");
  build_jacobian_pattern();
  ++counters_.jacobian_evals;
  prepare_diffusion(y);
  if (J.row_ptr != pattern_.row_ptr || J.col.size() != pattern_.col.size()) {
    J = pattern_;
  }
  const auto& nl = geom_.neighbors();
  const auto& vg = geom_.viscous_grad();
  const Box<Dim>& box = geom_.box();
  const auto c = coefficients<Dim>(phys_);
  const bool minus_fi = scheme_.flux == FluxForm::g_minus_fi;
  const bool compact = scheme_.viscous_flux == ViscousFlux::compact;
  constexpr int nw = Dim + 1;
  constexpr int nd = nw + nw * Dim;  // dual slots: w then grad w
  using D8 = Dual<nd>;
  using Jac = Eigen::Matrix<Real, nvar * Dim, nd>;        // dD / d(w, G)
  using Ew = Eigen::Matrix<Real, nvar, nw>;               // d(D.A) / dw
  using FG = Eigen::Matrix<Real, nvar, nw * Dim>;         // d(D.A) / dG at (u Dim + b)
  const Real g1 = (phys_.gas.gamma - 1.0) / phys_.gas.R;  // 1 / c_v

  // dD/d(w, G) at given arguments, by dual numbers.
  auto flux_jac = [&](const Real* w, const Real* G, bool heat) {
    D8 wd[nw], Gd[nw * Dim], Dd[nvar * Dim];
    for (int v = 0; v < nw; ++v) {
      wd[v] = D8(w[v]);
      wd[v].d[v] = 1;
    }
    for (int s = 0; s < nw * Dim; ++s) {
      Gd[s] = D8(G[s]);
      Gd[s].d[nw + s] = 1;
    }
    diffusive_flux<Dim, D8>(wd, Gd, c, heat, Dd);
    Jac Jf;
    for (int r = 0; r < nvar * Dim; ++r) Jf.row(r) = Dd[r].d.transpose();
    return Jf;
  };
  // Contractions with an area vector B: (D . B) rows.
  auto contract = [&](const Jac& Jf, const Vec<Dim>& B, Ew& E, FG& F) {
    E.setZero();
    F.setZero();
    for (int v = 0; v < nvar; ++v)
      for (int a = 0; a < Dim; ++a) {
        for (int u = 0; u < nw; ++u) E(v, u) += B[a] * Jf(v * Dim + a, u);
        for (int s = 0; s < nw * Dim; ++s) F(v, s) += B[a] * Jf(v * Dim + a, nw + s);
      }
  };
  // dw_m / dy_m (nw x nvar), V cancels: w depends on ratios of the conserved variables only.
  auto dw_dy = [&](Index m) {
    Eigen::Matrix<Real, nw, nvar> M = Eigen::Matrix<Real, nw, nvar>::Zero();
    const Real r = y[m * nvar];
    const Real E = y[m * nvar + nvar - 1] / r;
    Real u2 = 0;
    for (int b = 0; b < Dim; ++b) {
      const Real ub = wv_(b, m);
      u2 += ub * ub;
      M(b, 0) = -ub / r;
      M(b, 1 + b) = 1 / r;
      M(Dim, 1 + b) = -g1 * ub / r;
    }
    M(Dim, 0) = g1 * (-E + u2) / r;
    M(Dim, nvar - 1) = g1 / r;
    return M;
  };

#pragma omp parallel
  {
    std::vector<Index> slot(static_cast<std::size_t>(n_), -1);
    std::vector<Ew, Eigen::aligned_allocator<Ew>> acc;
#pragma omp for schedule(dynamic, 32)
    for (Index i = 0; i < n_; ++i) {
      const Index r0 = ring_offsets_[i], r1 = ring_offsets_[i + 1];
      acc.assign(static_cast<std::size_t>(r1 - r0), Ew::Zero());
      for (Index s = r0; s < r1; ++s) slot[ring_[s]] = s - r0;
      // d/dw_m of F : G_p, for every m in row p: G_p = sum_m w_m (x) c_pm (Eq. 97), with
      // c_pm = g_pm (m != p) and c_pp = -sum_{j != p} g_pj.
      auto chain = [&](Index p, const FG& F) {
        for (Index k = nl.begin(p); k < nl.end(p); ++k) {
          const Index m = nl.neighbor(k);
          const Vec<Dim> cf = m == p ? Vec<Dim>(self_coef_.col(p)) : Vec<Dim>(vg.col(k));
          Ew& t = acc[slot[m]];
          for (int u = 0; u < nw; ++u)
            for (int bb = 0; bb < Dim; ++bb) t.col(u) += F.col(u * Dim + bb) * cf[bb];
        }
      };
      Ew E;
      FG F, Hi = FG::Zero();
      Vec<Dim> A_sum = Vec<Dim>::Zero();
      for (Index k = nl.begin(i); k < nl.end(i); ++k)
        if (nl.neighbor(k) != i) A_sum += geom_.viscous_area(k);
      const Jac Ji = flux_jac(wv_.col(i).data(), wgrad_.col(i).data(), true);
      // Particle-i flux terms: -c D_i . A_sum (both forms) and 1/2 D_i . A_sum (average).
      const Real wi = (minus_fi ? -1.0 : 0.0) + (compact ? 0.0 : 0.5);
      if (wi != 0) {
        contract(Ji, Vec<Dim>(wi * A_sum), E, F);
        acc[slot[i]] += E;
        Hi += F;
      }
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        if (j == i) continue;
        const Vec<Dim> A = geom_.viscous_area(k);
        if (!compact) {  // 1/2 D_j . A_ij
          const Jac Jj = flux_jac(wv_.col(j).data(), wgrad_.col(j).data(), true);
          contract(Jj, Vec<Dim>(0.5 * A), E, F);
          acc[slot[j]] += E;
          chain(j, F);
          continue;
        }
        const auto f = compact_interface<Dim>(box, p_.x, wv_, wgrad_, i, j);
        const Vec<Dim> e = f.e;
        const Real r = f.r;
        contract(flux_jac(f.w.data(), f.G.data(), true), A, E, F);
        // d grad w_ij / d w_j = +e/r (x) e, / d w_i = -e/r; d / d grad w_p = 1/2 (I - e e^T).
        Ew Fe = Ew::Zero();
        for (int u = 0; u < nw; ++u)
          for (int a = 0; a < Dim; ++a) Fe.col(u) += F.col(u * Dim + a) * e[a];
        acc[slot[i]] += 0.5 * E - Fe / r;
        acc[slot[j]] += 0.5 * E + Fe / r;
        FG H = 0.5 * F;
        for (int u = 0; u < nw; ++u)
          for (int bb = 0; bb < Dim; ++bb) H.col(u * Dim + bb) -= 0.5 * Fe.col(u) * e[bb];
        Hi += H;
        chain(j, H);
      }
      chain(i, Hi);
      // Row i of the wall terms is added below (serial pass); write the interior part now.
      for (Index s = r0; s < r1; ++s) {
        const Index m = ring_[s];
        const Eigen::Matrix<Real, nvar, nvar> B = acc[s - r0] * dw_dy(m);
        for (int v = 1; v < nvar; ++v) {
          Real* row = J.val.data() + J.row_ptr[i * nvar + v] + (s - r0) * nvar;
          for (int u = 0; u < nvar; ++u) row[u] = B(v, u);
        }
      }
      J.val[J.row_ptr[i * nvar]] = 0.0;  // mass row: explicit zero on the diagonal
      for (Index s = r0; s < r1; ++s) slot[ring_[s]] = -1;
    }
  }

  // No-slip wall terms: d/dy of w_N (D_b - c D_j) . n for every particle j of each point.
  const Boundary<Dim>& b = geom_.boundary();
  if (b.empty()) return;
  auto add_block = [&](Index i, Index m, const Eigen::Matrix<Real, nvar, nw>& dw) {
    const Eigen::Matrix<Real, nvar, nvar> B = dw * dw_dy(m);
    const Index r0 = ring_offsets_[i], r1 = ring_offsets_[i + 1];
    const Index s =
        std::lower_bound(ring_.begin() + r0, ring_.begin() + r1, m) - ring_.begin() - r0;
    for (int v = 1; v < nvar; ++v) {
      Real* row = J.val.data() + J.row_ptr[i * nvar + v] + s * nvar;
      for (int u = 0; u < nvar; ++u) row[u] += B(v, u);
    }
  };
  for (Index q = 0; q < b.size(); ++q) {
    const BoundaryCondition<Dim>& bc = b.conditions[b.condition[q]];
    if (bc.type != BoundaryType::no_slip_wall) continue;
    const Vec<Dim> n = b.normal[q];
    Eigen::Matrix<Real, nw, 1> wq;
    Eigen::Matrix<Real, nw * Dim, 1> G;
    wall_values<Dim>(geom_, wv_, q, wq, G);
    const bool iso = bc.temperature > 0;
    Eigen::Matrix<Real, nw, 1> wb = wq, mask = Eigen::Matrix<Real, nw, 1>::Zero();
    wb.template head<Dim>() = b.velocity_at(q);
    mask.template head<Dim>().setOnes();
    if (iso) {
      wb[Dim] = bc.temperature;
      mask[Dim] = 1;
    }
    const Real pen = 2 * scheme_.effective_h_over_dx() / b.h[q];  // 2 / dx_q
    for (int v = 0; v < nw; ++v)
      for (int d = 0; d < Dim; ++d) G[v * Dim + d] += pen * (wb[v] - wq[v]) * n[d];
    Ew E;
    FG F;
    contract(flux_jac(wb.data(), G.data(), iso), n, E, F);
    // wb_v = wq_v where not prescribed; G = sum_a w_a g_a + pen (wb - wq) n.
    // d/dw_a: dwb = (1 - mask) N_a; dG[v][d] = g_a[d] + pen ((1-mask_v) - 1) N_a n[d].
    for (Index a = geom_.bq_begin(q); a < geom_.bq_end(q); ++a) {
      const Index j = geom_.bq_particle(a);
      const Real wN = b.weight[q] * geom_.bq_value(a);
      for (Index a2 = geom_.bq_begin(q); a2 < geom_.bq_end(q); ++a2) {
        const Index m = geom_.bq_particle(a2);
        const Real Nm = geom_.bq_viscous_value(a2);
        const Vec<Dim> gm = geom_.bq_viscous_grad(a2);
        Ew dw = Ew::Zero();
        for (int u = 0; u < nw; ++u) {
          dw.col(u) += E.col(u) * (1 - mask[u]) * Nm;
          for (int d = 0; d < Dim; ++d)
            dw.col(u) += F.col(u * Dim + d) * (gm[d] - pen * mask[u] * Nm * n[d]);
        }
        add_block(j, m, wN * dw);
      }
      if (minus_fi) {  // - w_N D_j . n: D_j reads w_j and grad w_j (one ring of j)
        Ew Ej;
        FG Fj;
        contract(flux_jac(wv_.col(j).data(), wgrad_.col(j).data(), true), Vec<Dim>(-wN * n), Ej,
                 Fj);
        add_block(j, j, Ej);
        for (Index k = nl.begin(j); k < nl.end(j); ++k) {
          const Index m = nl.neighbor(k);
          const Vec<Dim> cf = m == j ? Vec<Dim>(self_coef_.col(j)) : Vec<Dim>(vg.col(k));
          Ew t = Ew::Zero();
          for (int u = 0; u < nw; ++u)
            for (int bb = 0; bb < Dim; ++bb) t.col(u) += Fj.col(u * Dim + bb) * cf[bb];
          add_block(j, m, t);
        }
      }
    }
  }
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::viscous_stable_dt(const Real* y) const {
  if (!viscous_) return std::numeric_limits<Real>::infinity();
  const auto c = coefficients<Dim>(phys_);
  const Real factor = std::max(4.0 / 3.0 + phys_.bulk_ratio, phys_.gas.gamma / phys_.prandtl);
  const Real cv = phys_.gas.cv();
  Real dt = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < n_; ++i) {
    const Real r = y[i * nvar];
    Real ke = 0;
    for (int b = 0; b < Dim; ++b) ke += 0.5 * std::pow(y[i * nvar + 1 + b] / r, 2);
    const Real T = (y[i * nvar + nvar - 1] / r - ke) / cv;
    if (!(T > 0)) continue;  // check_state reports it
    const Real rho = r / p_.volume[i];
    const Real nu = factor * viscosity<Real, Dim>(T, c) / rho;
    dt = std::min(dt, viscous_dt_coefficient * std::pow(p_.volume[i], 2.0 / Dim) / nu);
  }
  return dt;
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::implicit_spectral_radius(const Real* y, int iterations) {
  if (!viscous_) return 0;
  CsrMatrix J = pattern_;
  jacobian_implicit(0.0, y, J);
  std::vector<Real> v(static_cast<std::size_t>(size_)), w(v.size());
  for (std::size_t a = 0; a < v.size(); ++a) v[a] = 1.0 + 0.37 * std::sin(1.7 * a);  // generic
  Real lambda = 0;
  for (int it = 0; it < iterations; ++it) {
    Real norm = 0;
    for (Index r = 0; r < J.rows; ++r) {
      Real s = 0;
      for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k) s += J.val[k] * v[J.col[k]];
      w[r] = s;
      norm += s * s;
    }
    norm = std::sqrt(norm);
    Real vn = 0;
    for (Real x : v) vn += x * x;
    lambda = norm / std::sqrt(vn);
    if (!(norm > 0)) break;
    for (std::size_t a = 0; a < v.size(); ++a) v[a] = w[a] / norm;
  }
  return lambda;
}

template struct FlowPhysics<2>;
template void SemiDiscreteOperator<2>::prepare_diffusion(const Real*);
template void SemiDiscreteOperator<2>::add_diffusive_fluxes(Real*) const;
template void SemiDiscreteOperator<2>::add_boundary_diffusive_fluxes(Real*) const;
template void SemiDiscreteOperator<2>::rhs_implicit(Real, const Real*, Real*);
template void SemiDiscreteOperator<2>::build_jacobian_pattern() const;
template void SemiDiscreteOperator<2>::build_ring() const;
template double SemiDiscreteOperator<2>::estimated_direct_lu_nnz() const;
template const CsrMatrix& SemiDiscreteOperator<2>::jacobian_pattern() const;
template void SemiDiscreteOperator<2>::jacobian_implicit(Real, const Real*, CsrMatrix&);
template Real SemiDiscreteOperator<2>::viscous_stable_dt(const Real*) const;
template Real SemiDiscreteOperator<2>::implicit_spectral_radius(const Real*, int);

}  // namespace mlsale
