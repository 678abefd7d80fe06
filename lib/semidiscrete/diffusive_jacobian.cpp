// DiffusiveTerm's exact Jacobian d f_I / d y (diffusive_term.hpp), on the two-ring pattern.
//
// The Jacobian is exact: D is written once as a template on the scalar type
// (diffusive_flux.hpp) and differentiated in forward mode (Eigen's AutoDiffScalar) with
// respect to its (w, grad w) arguments; the chain rule through the linear gradient maps
// (Eq. 97) and through w(y) = (rho u / rho, (rho E / rho - |u|^2/2)/c_v) is assembled by hand
// below. The stencil reaches neighbours of neighbours (two-ring pattern).
#include <Eigen/Core>  // before the unsupported module, which assumes it
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <vector>

#include "core/errors.hpp"
#include "linalg/sparse_lu.hpp"
#include "semidiscrete/diffusive_flux.hpp"
#include "semidiscrete/diffusive_term.hpp"

namespace mlsale {

using detail::coefficients;
using detail::compact_interface;
using detail::diffusive_flux;
using detail::ViscousCoefficients;
using detail::wall_values;

namespace {

// Derivatives of D and of its contractions with an area vector, for Dim.
template <int Dim>
struct FluxDerivatives {
  static constexpr int nvar = Dim + 2;
  static constexpr int nw = Dim + 1;
  static constexpr int nd = nw + nw * Dim;  // derivative slots: w then grad w
  // Forward-mode derivatives by Eigen's AutoDiffScalar with a fixed-size derivative vector (no
  // heap): its expression templates evaluate each derivative without temporaries, which made
  // the assembly ~40 % faster than the hand-written dual numbers it replaced, with the same
  // bits for a constant viscosity (docs/design-notes.md).
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<Real, nd, 1>>;
  using Jac = Eigen::Matrix<Real, nvar * Dim, nd>;  // dD / d(w, G)
  using Ew = Eigen::Matrix<Real, nvar, nw>;         // d(D.A) / dw
  using FG = Eigen::Matrix<Real, nvar, nw * Dim>;   // d(D.A) / dG at (u Dim + b)

  // dD/d(w, G) at given arguments, in forward mode.
  static Jac flux_jac(const Real* w, const Real* G, const ViscousCoefficients<Dim>& c, bool heat) {
    AD wd[nw], Gd[nw * Dim], Dd[nvar * Dim];
    for (int v = 0; v < nw; ++v) wd[v] = AD(w[v], nd, v);  // unit derivative in slot v
    for (int s = 0; s < nw * Dim; ++s) Gd[s] = AD(G[s], nd, nw + s);
    diffusive_flux<Dim, AD>(wd, Gd, c, heat, Dd);
    Jac Jf;
    for (int r = 0; r < nvar * Dim; ++r) Jf.row(r) = Dd[r].derivatives().transpose();
    return Jf;
  }
  // Contractions with an area vector B: (D . B) rows.
  static void contract(const Jac& Jf, const Vec<Dim>& B, Ew& E, FG& F) {
    E.setZero();
    F.setZero();
    for (int v = 0; v < nvar; ++v)
      for (int a = 0; a < Dim; ++a) {
        for (int u = 0; u < nw; ++u) E(v, u) += B[a] * Jf(v * Dim + a, u);
        for (int s = 0; s < nw * Dim; ++s) F(v, s) += B[a] * Jf(v * Dim + a, nw + s);
      }
  }
  // dw_m / dy_m (nw x nvar) from the V U block ym of particle m and its w_m = (u, T); V
  // cancels: w depends on ratios of the conserved variables only. g1 = 1 / c_v.
  static Eigen::Matrix<Real, nw, nvar> dw_dy(const Real* ym, const Real* wm, Real g1) {
    Eigen::Matrix<Real, nw, nvar> M = Eigen::Matrix<Real, nw, nvar>::Zero();
    const Real r = ym[0];
    const Real E = ym[nvar - 1] / r;
    Real u2 = 0;
    for (int b = 0; b < Dim; ++b) {
      const Real ub = wm[b];
      u2 += ub * ub;
      M(b, 0) = -ub / r;
      M(b, 1 + b) = 1 / r;
      M(Dim, 1 + b) = -g1 * ub / r;
    }
    M(Dim, 0) = g1 * (-E + u2) / r;
    M(Dim, nvar - 1) = g1 / r;
    return M;
  }
};

}  // namespace

template <int Dim>
void DiffusiveTerm<Dim>::build_ring(const TermContext<Dim>& c) const {
  if (!ring_.row_ptr.empty()) return;
  // Two-ring of the neighbour graph (rhs_i reads grad w_j, j in N(i), which reads N(j)), plus
  // every pair of particles sharing a wall quadrature point.
  const Geometry<Dim>& geom = c.geom;
  const Index n = c.layout.n;
  const auto& nl = geom.neighbors();
  std::vector<std::vector<Index>> ring(static_cast<std::size_t>(n));
  std::vector<char> mark(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i) {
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
  const Boundary<Dim>& b = geom.boundary();
  for (Index q = 0; q < b.size(); ++q) {
    if (b.conditions[b.condition[q]].type != BoundaryType::no_slip_wall) continue;
    // rhs_j reads w at every particle of the point's support, and (g - F_i form) grad w_j.
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a)
      for (Index a2 = geom.bq_begin(q); a2 < geom.bq_end(q); ++a2)
        ring[geom.bq_particle(a)].push_back(geom.bq_particle(a2));
  }
  ring_ = csr_pattern(ring, n);
}

template <int Dim>
double DiffusiveTerm<Dim>::estimated_direct_lu_nnz(const TermContext<Dim>& c) const {
  if (pattern_ready_) {
    SparseLu probe;
    probe.analyse(pattern_);
    return probe.estimated_lu_nnz();
  }
  // The Jacobian is the two-ring graph with a dense (nvar-1) x nvar block per edge, plus the
  // mass rows' diagonal. KLU's block triangular form splits the mass unknowns off (their rows
  // hold only the diagonal), leaving their columns as off-diagonal entries, and AMD on a graph
  // of dense b x b blocks fills b^2 times the scalar graph's factors. So the analysis runs on
  // the scalar graph, nvar^2 times smaller. Against the full analysis, on the cases of
  // docs/viscous.md: within 2 % (tests/test_preconditioner.cpp).
  // Asked twice per auto run (the method choice, then the linear solver choice): the ring is
  // built once for the operator's (fixed) cloud, and so is its estimate.
  if (lu_estimate_ >= 0) return lu_estimate_;
  build_ring(c);
  SparseLu probe;
  probe.analyse(ring_);
  constexpr double b = nvar - 1;
  lu_estimate_ = b * b * probe.estimated_lu_nnz() + b * static_cast<double>(ring_.col.size()) +
                 static_cast<double>(c.layout.n);
  return lu_estimate_;
}

template <int Dim>
const CsrMatrix& DiffusiveTerm<Dim>::pattern(const TermContext<Dim>& c) const {
  if (pattern_ready_) return pattern_;
  // Mass rows have no diffusive flux: only their diagonal is stored (written as an explicit
  // zero). The other rows of particle i hold the nvar x nvar blocks of its two-ring.
  build_ring(c);
  const StateLayout<Dim>& L = c.layout;
  pattern_ =
      csr_pattern(L.conserved_size(), L.conserved_size(), [&](Index row, std::vector<Index>& cols) {
        const Index i = row / nvar;
        if (row == L.conserved(i)) {
          cols.push_back(row);
          return;
        }
        for (Index s = ring_.row_ptr[i]; s < ring_.row_ptr[i + 1]; ++s)
          for (int u = 0; u < nvar; ++u) cols.push_back(L.conserved(ring_.col[s], u));
      });
  ++pattern_builds_;
  pattern_ready_ = true;
  return pattern_;
}

template <int Dim>
void DiffusiveTerm<Dim>::jacobian(const TermContext<Dim>& c, const Real* y, CsrMatrix& J) {
  const CsrMatrix& P = pattern(c);
  prepare(c, y);
  if (J.row_ptr != P.row_ptr || J.col.size() != P.col.size()) {
    J = P;
  }
  using K = FluxDerivatives<Dim>;
  using Jac = typename K::Jac;
  using Ew = typename K::Ew;
  using FG = typename K::FG;
  const Geometry<Dim>& geom = c.geom;
  const StateLayout<Dim>& L = c.layout;
  const Index n = L.n;
  const auto& nl = geom.neighbors();
  const auto& vg = geom.viscous_grad();
  const Box<Dim>& box = geom.box();
  const auto vc = coefficients<Dim>(c.physics);
  const bool minus_fi = c.scheme.flux == FluxForm::g_minus_fi;
  const bool compact = c.scheme.viscous_flux == ViscousFlux::compact;
  const Real g1 = (c.physics.gas.gamma - 1.0) / c.physics.gas.R;  // 1 / c_v
  const std::vector<Index>& rp = ring_.row_ptr;
  const std::vector<Index>& ring = ring_.col;

#pragma omp parallel
  {
    std::vector<Index> slot(static_cast<std::size_t>(n), -1);
    std::vector<Ew, Eigen::aligned_allocator<Ew>> acc;
#pragma omp for schedule(dynamic, 32)
    for (Index i = 0; i < n; ++i) {
      const Index r0 = rp[i], r1 = rp[i + 1];
      acc.assign(static_cast<std::size_t>(r1 - r0), Ew::Zero());
      for (Index s = r0; s < r1; ++s) slot[ring[s]] = s - r0;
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
        if (nl.neighbor(k) != i) A_sum += geom.viscous_area(k);
      const Jac Ji = K::flux_jac(wv_.col(i).data(), wgrad_.col(i).data(), vc, true);
      // Particle-i flux terms: -c D_i . A_sum (both forms) and 1/2 D_i . A_sum (average).
      const Real wi = (minus_fi ? -1.0 : 0.0) + (compact ? 0.0 : 0.5);
      if (wi != 0) {
        K::contract(Ji, Vec<Dim>(wi * A_sum), E, F);
        acc[slot[i]] += E;
        Hi += F;
      }
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        if (j == i) continue;
        const Vec<Dim> A = geom.viscous_area(k);
        if (!compact) {  // 1/2 D_j . A_ij
          const Jac Jj = K::flux_jac(wv_.col(j).data(), wgrad_.col(j).data(), vc, true);
          K::contract(Jj, Vec<Dim>(0.5 * A), E, F);
          acc[slot[j]] += E;
          chain(j, F);
          continue;
        }
        const auto f = compact_interface<Dim>(box, c.particles.x, wv_, wgrad_, i, j);
        const Vec<Dim> e = f.e;
        const Real r = f.r;
        K::contract(K::flux_jac(f.w.data(), f.G.data(), vc, true), A, E, F);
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
        const Index m = ring[s];
        const Eigen::Matrix<Real, nvar, nvar> B =
            acc[s - r0] * K::dw_dy(y + L.conserved(m), wv_.col(m).data(), g1);
        for (int v = 1; v < nvar; ++v) {
          Real* row = J.val.data() + J.row_ptr[L.conserved(i, v)] + (s - r0) * nvar;
          for (int u = 0; u < nvar; ++u) row[u] = B(v, u);
        }
      }
      J.val[J.row_ptr[L.conserved(i)]] = 0.0;  // mass row: explicit zero on the diagonal
      for (Index s = r0; s < r1; ++s) slot[ring[s]] = -1;
    }
  }
  add_wall_jacobian(c, y, J);
}

template <int Dim>
void DiffusiveTerm<Dim>::add_wall_jacobian(const TermContext<Dim>& c, const Real* y,
                                           CsrMatrix& J) const {
  // No-slip wall terms: d/dy of w_N (D_b - c D_j) . n for every particle j of each point.
  const Geometry<Dim>& geom = c.geom;
  const Boundary<Dim>& b = geom.boundary();
  if (b.empty()) return;
  using K = FluxDerivatives<Dim>;
  using Ew = typename K::Ew;
  using FG = typename K::FG;
  const StateLayout<Dim>& L = c.layout;
  const auto& nl = geom.neighbors();
  const auto& vg = geom.viscous_grad();
  const auto vc = coefficients<Dim>(c.physics);
  const bool minus_fi = c.scheme.flux == FluxForm::g_minus_fi;
  const Real g1 = (c.physics.gas.gamma - 1.0) / c.physics.gas.R;  // 1 / c_v
  auto add_block = [&](Index i, Index m, const Eigen::Matrix<Real, nvar, nw>& dw) {
    const Eigen::Matrix<Real, nvar, nvar> B =
        dw * K::dw_dy(y + L.conserved(m), wv_.col(m).data(), g1);
    const Index r0 = ring_.row_ptr[i];
    const Index s = ring_.find(i, m) - r0;
    for (int v = 1; v < nvar; ++v) {
      Real* row = J.val.data() + J.row_ptr[L.conserved(i, v)] + s * nvar;
      for (int u = 0; u < nvar; ++u) row[u] += B(v, u);
    }
  };
  for (Index q = 0; q < b.size(); ++q) {
    const BoundaryCondition<Dim>& bc = b.conditions[b.condition[q]];
    if (bc.type != BoundaryType::no_slip_wall) continue;
    const Vec<Dim> n = b.normal[q];
    Eigen::Matrix<Real, nw, 1> wq;
    Eigen::Matrix<Real, nw * Dim, 1> G;
    wall_values<Dim>(geom, wv_, q, wq, G);
    const bool iso = bc.temperature > 0;
    Eigen::Matrix<Real, nw, 1> wb = wq, mask = Eigen::Matrix<Real, nw, 1>::Zero();
    wb.template head<Dim>() = b.velocity_at(q);
    mask.template head<Dim>().setOnes();
    if (iso) {
      wb[Dim] = bc.temperature;
      mask[Dim] = 1;
    }
    const Real pen = detail::wall_penalty(c.scheme, b.h[q]);
    for (int v = 0; v < nw; ++v)
      for (int d = 0; d < Dim; ++d) G[v * Dim + d] += pen * (wb[v] - wq[v]) * n[d];
    Ew E;
    FG F;
    K::contract(K::flux_jac(wb.data(), G.data(), vc, iso), n, E, F);
    // wb_v = wq_v where not prescribed; G = sum_a w_a g_a + pen (wb - wq) n.
    // d/dw_a: dwb = (1 - mask) N_a; dG[v][d] = g_a[d] + pen ((1-mask_v) - 1) N_a n[d].
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a) {
      const Index j = geom.bq_particle(a);
      const Real wN = b.weight[q] * geom.bq_viscous_spread(a);
      for (Index a2 = geom.bq_begin(q); a2 < geom.bq_end(q); ++a2) {
        const Index m = geom.bq_particle(a2);
        const Real Nm = geom.bq_viscous_value(a2);
        const Vec<Dim> gm = geom.bq_viscous_grad(a2);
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
        K::contract(K::flux_jac(wv_.col(j).data(), wgrad_.col(j).data(), vc, true),
                    Vec<Dim>(-wN * n), Ej, Fj);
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

#define MLSALE_INSTANTIATE(D)                                                               \
  template void DiffusiveTerm<D>::build_ring(const TermContext<D>&) const;                  \
  template double DiffusiveTerm<D>::estimated_direct_lu_nnz(const TermContext<D>&) const;   \
  template const CsrMatrix& DiffusiveTerm<D>::pattern(const TermContext<D>&) const;         \
  template void DiffusiveTerm<D>::jacobian(const TermContext<D>&, const Real*, CsrMatrix&); \
  template void DiffusiveTerm<D>::add_wall_jacobian(const TermContext<D>&, const Real*,     \
                                                    CsrMatrix&) const;
MLSALE_INSTANTIATE(2)
MLSALE_INSTANTIATE(3)
#undef MLSALE_INSTANTIATE

}  // namespace mlsale
