// AdvectiveTerm (advective_term.hpp): the advective pair fluxes of Eq. 15,
// - sum_j [G_ij - F_i] . A_ij or - sum_j G_ij . A_ij, between states reconstructed by Eq. 97/98.
// The volume evolution of Eq. 20 that shares the interface velocities is MotionTerm's.
//
// With antisymmetric areas (Eq. 81, A_ji = -A_ij exactly) the Riemann flux of a pair is evaluated
// once, by the row of the smaller index, stored, and read with the opposite sign by the other
// row: G(UR, UL, -n) = -G(UL, UR, n) holds exactly that way, and each Riemann solve is done once.
// Rows are then gathered independently, so neither pass has write conflicts and the result has
// the same bits on any number of threads. Collocation areas are not antisymmetric: there each
// row solves its own pairs.
#include <emmintrin.h>
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/LU>  // determinant and inverse of the moment matrix (limiter = gizmo)

#include "core/errors.hpp"

#include "semidiscrete/advective_term.hpp"

namespace mlsale {

namespace {

template <int Dim, class Prim>
bool admissible(const Prim& q) {
  return q[0] > 0 && q[Dim + 1] > 0 && q.allFinite();
}

}  // namespace

// The helpers of the batched kernel take and return vectors by value; they are inlined into the
// kernel, so the vector ABI GCC warns about (-Wpsabi, reported at the end of the file: the
// pragma stays on) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
namespace batch {
namespace base {
#include "semidiscrete/advective_term_batch.hpp"
}  // namespace base
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define MLSALE_BATCH_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define MLSALE_BATCH_AVX 1
namespace avx2 {
#include "semidiscrete/advective_term_batch.hpp"
}  // namespace avx2
#undef MLSALE_BATCH_AVX
#pragma GCC pop_options
#endif
constexpr int W = base::W;
using base::Inputs;

// |A_ij| G_ij of pairs q .. q + W - 1 with the widest instructions the processor has.
template <int Dim, bool LowMach>
void hllc(const Inputs<Dim>& in, Index q, const Real* w, Real* const out[Dim + 2]) {
#ifdef MLSALE_BATCH_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    avx2::Inputs<Dim> a{in.prim, in.grad, in.phi, in.i, in.j, in.anorm, {}, {}, in.gas};
    for (int k = 0; k < Dim; ++k) {
      a.n[k] = in.n[k];
      a.half[k] = in.half[k];
    }
    return avx2::hllc<Dim, LowMach>(a, q, w, out);
  }
#endif
  base::hllc<Dim, LowMach>(in, q, w, out);
}

}  // namespace batch

template <int Dim>
AdvectiveTerm<Dim>::AdvectiveTerm(const SchemeSettings& s, Index n) : riemann_(s.riemann) {
  if (s.reconstruction != Reconstruction::first_order) grad_.setZero(nvar * Dim, n);
  if (s.reconstruction == Reconstruction::quadratic) hess_.setZero(nvar * Dim * (Dim + 1) / 2, n);
  phi_.setOnes(nvar, n);
}

template <int Dim>
void AdvectiveTerm<Dim>::reconstruct(const TermContext<Dim>& c) {
  const SchemeSettings& scheme = c.scheme;
  if (scheme.reconstruction == Reconstruction::first_order) return;
  const Index n = c.layout.n;
  const auto& prim = c.prim;
  const ParticleSet<Dim>& p = c.particles;
  const auto& nl = c.geom.neighbors();
  const auto& sf = c.geom.shape();
  const bool quad = scheme.reconstruction == Reconstruction::quadratic;
  constexpr int nh = Dim * (Dim + 1) / 2;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    // Eq. 97/98: grad q_i = sum_j (q_j - q_i) grad N_ji
    Eigen::Matrix<Real, nvar * Dim, 1> g = Eigen::Matrix<Real, nvar * Dim, 1>::Zero();
    Eigen::Matrix<Real, nvar * nh, 1> H = Eigen::Matrix<Real, nvar * nh, 1>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Eigen::Matrix<Real, nvar, 1> dq = prim.col(j) - prim.col(i);
      for (int a = 0; a < Dim; ++a) g.template segment<nvar>(nvar * a) += dq * sf.grad(a, k);
      if (quad)
        for (int m = 0; m < nh; ++m) H.template segment<nvar>(nvar * m) += dq * sf.hess(m, k);
    }
    grad_.col(i) = g;
    if (quad) hess_.col(i) = H;
  }
  if (scheme.limiter == Limiter::none) return;

  const Box<Dim>& box = c.geom.box();
  using Values = Eigen::Matrix<Real, nvar, 1>;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Values qmin = prim.col(i), qmax = prim.col(i);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      // Only interacting pairs: list entries inside the Verlet skin but outside both supports
      // must not change the result, or it would depend on when the list was last rebuilt.
      if (c.geom.area(k).squaredNorm() == 0) continue;
      qmin = qmin.cwiseMin(prim.col(nl.neighbor(k)));
      qmax = qmax.cwiseMax(prim.col(nl.neighbor(k)));
    }
    const Values qi = prim.col(i);
    Values phi = Values::Ones();
    if (scheme.limiter == Limiter::gizmo) {
      phi_.col(i) = gizmo_cell_factors(c, i, qmin, qmax);
      continue;
    }
    const Real eps2 = venkatakrishnan_eps2(scheme.venkat_k, std::pow(p.volume[i], 1.0 / Dim));
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || c.geom.area(k).squaredNorm() == 0) continue;
      const Vec<Dim> half = 0.5 * box.displacement(p.x.col(i), p.x.col(j));
      Values delta = Values::Zero();
      for (int a = 0; a < Dim; ++a)
        delta += grad_.col(i).template segment<nvar>(nvar * a) * half[a];
      phi = phi.cwiseMin(limiter_factor<nvar>(scheme.limiter, qi, qmin, qmax, delta, eps2));
    }
    phi_.col(i) = phi;
  }
}

template <int Dim>
typename AdvectiveTerm<Dim>::Prim AdvectiveTerm<Dim>::gizmo_cell_factors(const TermContext<Dim>& c,
                                                                         Index i, const Prim& qmin,
                                                                         const Prim& qmax) const {
  // The cell-wise stage of GIZMO's limiter (reconstruction.hpp, gizmo_cell_factor): reach
  // alpha h_lim with h_lim = max(support radius, farthest interacting neighbour), alpha raised
  // with the condition number of E_i = sum_j W_ij r_ij r_ij^T (the least-squares moment matrix),
  // measured as |E|_F |E^-1|_F / Dim so that an isotropic neighbourhood gives 1.
  const SchemeSettings& scheme = c.scheme;
  Prim phi = Prim::Ones();
  if (!(scheme.gizmo_reach > 0)) return phi;
  const ParticleSet<Dim>& p = c.particles;
  const auto& nl = c.geom.neighbors();
  const Kernel& W = c.geom.kernel();
  const Real h = p.h[i];
  Mat<Dim> E = Mat<Dim>::Zero();
  Real rmax = 0;
  for (Index k = nl.begin(i); k < nl.end(i); ++k) {
    const Index j = nl.neighbor(k);
    if (j == i || c.geom.area(k).squaredNorm() == 0) continue;
    const Vec<Dim> r = c.geom.box().displacement(p.x.col(i), p.x.col(j));
    const Real d = r.norm();
    rmax = std::max(rmax, d);
    E += W.value(d, h) * r * r.transpose();
  }
  const Real det = E.determinant();
  const Real cond =
      det > 0 ? E.norm() * E.inverse().norm() / Dim : std::numeric_limits<Real>::infinity();
  const Real reach = gizmo_reach(scheme.gizmo_reach, cond) * std::max(W.kappa() * h, rmax);
  for (int v = 0; v < nvar; ++v) {
    Real g2 = 0;
    for (int a = 0; a < Dim; ++a) g2 += grad_(v + nvar * a, i) * grad_(v + nvar * a, i);
    phi(v) = gizmo_cell_factor(std::sqrt(g2), qmax(v) - c.prim(v, i), qmin(v) - c.prim(v, i), reach,
                               scheme.gizmo_overshoot);
  }
  return phi;
}

template <int Dim>
void AdvectiveTerm<Dim>::update_pair_table(const TermContext<Dim>& c) const {
  PairTable& t = table_;
  if (t.geom == &c.geom && t.version == c.geom.updates()) return;
  const auto& nl = c.geom.neighbors();
  const ParticleSet<Dim>& p = c.particles;
  const Box<Dim>& box = c.geom.box();
  const Index n = c.layout.n;
  if (n > std::numeric_limits<std::int32_t>::max())
    throw Error("AdvectiveTerm: more than 2^31 particles");
  // Rebuilt at every geometry update on moving clouds, so in parallel: count per row, prefix
  // sums, fill per row. The values are the expressions of the per-pair code (the same bits).
  auto interacts = [&](Index k) { return c.geom.area(k).norm() > 0; };
  std::vector<Index> first(static_cast<std::size_t>(n) + 1, 0);
  t.row_begin.assign(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Index own = 0, entries = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || !interacts(k)) continue;
      if (j > i) ++own;
      // A pair without an id (A_ji = 0 although A_ij != 0: not antisymmetric) has no flux.
      if (j > i || interacts(nl.reverse(k))) ++entries;
    }
    first[static_cast<std::size_t>(i) + 1] = own;
    t.row_begin[static_cast<std::size_t>(i) + 1] = entries;
  }
  for (Index i = 0; i < n; ++i) {
    first[static_cast<std::size_t>(i) + 1] += first[static_cast<std::size_t>(i)];
    t.row_begin[static_cast<std::size_t>(i) + 1] += t.row_begin[static_cast<std::size_t>(i)];
  }
  const Index np = first.back();
  if (np >= (Index{1} << 30))  // row_entry holds 2 p + 1 in 32 bits
    throw Error("AdvectiveTerm: more than 2^30 interacting pairs");
  t.i.resize(static_cast<std::size_t>(np));
  t.j.resize(static_cast<std::size_t>(np));
  t.anorm.resize(static_cast<std::size_t>(np));
  t.n.resize(np, Dim);
  t.half.resize(np, Dim);
  t.row_entry.resize(static_cast<std::size_t>(t.row_begin.back()));
  t.asum_norm.assign(static_cast<std::size_t>(n), 0);
  t.asum_dir.setZero(Dim, n);
  // Pair ids in row order: pair_of[k] for the entry k = (i, j > i), -1 for no interaction.
  std::vector<std::int32_t> pair_of(static_cast<std::size_t>(nl.pairs()), -1);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Index q = first[static_cast<std::size_t>(i)];
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j <= i) continue;
      const Vec<Dim> A = c.geom.area(k);
      const Real Anorm = A.norm();
      if (!(Anorm > 0)) continue;
      pair_of[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(q);
      t.i[static_cast<std::size_t>(q)] = static_cast<std::int32_t>(i);
      t.j[static_cast<std::size_t>(q)] = static_cast<std::int32_t>(j);
      t.anorm[static_cast<std::size_t>(q)] = Anorm;
      t.n.row(q) = (A / Anorm).transpose();
      t.half.row(q) = (0.5 * box.displacement(p.x.col(i), p.x.col(j))).transpose();
      ++q;
    }
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Index e = t.row_begin[static_cast<std::size_t>(i)];
    Vec<Dim> A_sum = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = c.geom.area(k);
      if (!(A.norm() > 0)) continue;
      const Index id = pair_of[static_cast<std::size_t>(j > i ? k : nl.reverse(k))];
      if (id >= 0)
        t.row_entry[static_cast<std::size_t>(e++)] =
            static_cast<std::int32_t>(j > i ? 2 * id + 1 : 2 * id);
      A_sum += A;
    }
    const Real An = A_sum.norm();
    t.asum_norm[static_cast<std::size_t>(i)] = An;
    if (An > 0) t.asum_dir.col(i) = A_sum / An;
  }
  t.geom = &c.geom;
  t.version = c.geom.updates();
}

template <int Dim>
void AdvectiveTerm<Dim>::table_fluxes(const TermContext<Dim>& c, const MotionTerm<Dim>& motion,
                                      Index begin, Index end) const {
  const PairTable& t = table_;
  const IdealGas& gas = c.physics.gas;
  const bool low_mach = c.scheme.low_mach != LowMachFix::none;
  const Reconstruction recon = c.scheme.reconstruction;
  Index q = begin;
  // The batched kernel covers the default scheme (HLLC with Einfeldt speeds, first-order or
  // linear reconstruction, with or without the low-Mach fix) in 2D and 3D; other choices take
  // the per-pair path below.
  if (batched_kernels && riemann_ == RiemannSolver::hllc && recon != Reconstruction::quadratic &&
      c.scheme.limiter != Limiter::gizmo) {
    batch::Inputs<Dim> in{c.prim.data(),
                          recon == Reconstruction::linear ? grad_.data() : nullptr,
                          phi_.data(),
                          t.i.data(),
                          t.j.data(),
                          t.anorm.data(),
                          {},
                          {},
                          gas};
    for (int a = 0; a < Dim; ++a) {
      in.n[a] = t.n.col(a).data();
      in.half[a] = t.half.col(a).data();
    }
    Real* out[nvar];
    for (int v = 0; v < nvar; ++v) out[v] = pair_aflux_.col(v).data();
    alignas(32) Real w[Dim * batch::W];
    for (; q + batch::W <= end; q += batch::W) {
      for (int l = 0; l < batch::W; ++l) {
        const Vec<Dim> wij =
            motion.interface_velocity(t.i[q + l], t.j[q + l], t.n.row(q + l).transpose());
        for (int a = 0; a < Dim; ++a) w[batch::W * a + l] = wij[a];
      }
      if (low_mach)
        batch::hllc<Dim, true>(in, q, w, out);
      else
        batch::hllc<Dim, false>(in, q, w, out);
    }
  }
  // The remaining pairs one at a time (face_states: the reconstruction of docs/riemann.md).
  for (; q < end; ++q) {
    const Index i = t.i[q], j = t.j[q];
    const Vec<Dim> nij = t.n.row(q).transpose(), half = t.half.row(q).transpose();
    Prim qL, qR;
    face_states(c, i, j, half, qL, qR);
    const Vec<Dim> wij = motion.interface_velocity(i, j, nij);
    pair_aflux_.row(q) = (t.anorm[q] * face_flux(qL, qR, nij, wij, gas, low_mach)).transpose();
  }
}

template <int Dim>
typename AdvectiveTerm<Dim>::Prim AdvectiveTerm<Dim>::extrapolate(const TermContext<Dim>& c,
                                                                  Index a,
                                                                  const Vec<Dim>& s) const {
  Prim q = c.prim.col(a);
  if (c.scheme.reconstruction == Reconstruction::first_order) return q;
  Prim dq = Prim::Zero();
  for (int m = 0; m < Dim; ++m) dq += grad_.col(a).template segment<nvar>(nvar * m) * s[m];
  if (c.scheme.reconstruction == Reconstruction::quadratic) {
    int m = 0;
    for (int x = 0; x < Dim; ++x)
      for (int y = x; y < Dim; ++y, ++m)
        dq += hess_.col(a).template segment<nvar>(nvar * m) * ((x == y ? 0.5 : 1.0) * s[x] * s[y]);
  }
  return Prim(q + phi_.col(a).cwiseProduct(dq));
}

template <int Dim>
void AdvectiveTerm<Dim>::face_states(const TermContext<Dim>& c, Index i, Index j,
                                     const Vec<Dim>& half, Prim& qL, Prim& qR) const {
  const auto& prim = c.prim;
  qL = extrapolate(c, i, half);
  qR = extrapolate(c, j, Vec<Dim>(-half));
  if (c.scheme.limiter == Limiter::gizmo &&
      c.scheme.reconstruction != Reconstruction::first_order) {
    // Hopkins 2015 Eq. B2-B3 at the midpoint (frac = 1/2): GIZMO's pairwise stage
    const Real psi1 = c.scheme.gizmo_psi1, psi2 = c.scheme.gizmo_psi2;
    for (int v = 0; v < nvar; ++v) {
      qL[v] = gizmo_pair_limit(prim(v, i), prim(v, j), qL[v], 0.5, psi1, psi2);
      qR[v] = gizmo_pair_limit(prim(v, j), prim(v, i), qR[v], 0.5, psi1, psi2);
    }
  }
  if (!admissible<Dim>(qL) || !admissible<Dim>(qR)) {  // positivity fallback: first order
    qL = prim.col(i);
    qR = prim.col(j);
  }
}

template <int Dim>
void AdvectiveTerm<Dim>::add(const TermContext<Dim>& c, const MotionTerm<Dim>& motion,
                             Real* ydot) const {
  const SchemeSettings& scheme = c.scheme;
  const Index n = c.layout.n;
  const auto& w = c.w;
  const ParticleSet<Dim>& p = c.particles;
  const auto& nl = c.geom.neighbors();
  const Box<Dim>& box = c.geom.box();
  const IdealGas& gas = c.physics.gas;
  const bool minus_fi = scheme.flux == FluxForm::g_minus_fi;
  const bool low_mach = scheme.low_mach != LowMachFix::none;
  const StateLayout<Dim>& L = c.layout;

  if (scheme.area != AreaForm::collocation) {
    // One Riemann solve per interacting pair, stored; each row gathers its pairs' fluxes with
    // the signs of Eq. 81 in the order of its neighbour row (the bits of the per-row loop).
    update_pair_table(c);
    const PairTable& t = table_;
    const Index np = static_cast<Index>(t.i.size());
    if (pair_aflux_.rows() != np) pair_aflux_.resize(np, nvar);
#pragma omp parallel
    {
      // Static contiguous chunks of whole batches: any thread count gives the same fluxes.
      const Index nt = omp_get_num_threads(), id = omp_get_thread_num();
      const Index nb = (np + batch::W - 1) / batch::W;
      const Index b0 = nb * id / nt, b1 = nb * (id + 1) / nt;
      table_fluxes(c, motion, std::min(np, b0 * batch::W), std::min(np, b1 * batch::W));
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      State rhs = State::Zero();
      for (Index e = t.row_begin[i]; e < t.row_begin[i + 1]; ++e) {
        // rhs - G and rhs + (-G) are the same IEEE operation: the sign costs no branch and
        // changes no bit.
        const Index id = t.row_entry[e];
        const Real sign = (id & 1) ? -1.0 : 1.0;
        for (int v = 0; v < nvar; ++v) rhs[v] += sign * pair_aflux_(id >> 1, v);
      }
      if (minus_fi) {
        // + sum_j F_w(U_i) . A_ij = F_w(U_i) . (sum_j A_ij): F_w is linear in the area vector.
        const Real An = t.asum_norm[i];
        if (An > 0) {
          const State Ui = p.U.col(i);
          rhs += An * Model::ale_flux(Ui, Vec<Dim>(t.asum_dir.col(i)), Vec<Dim>(w.col(i)), gas);
        }
      }
      for (int v = 0; v < nvar; ++v) ydot[L.conserved(i, v)] += rhs[v];
    }
    return;
  }

  // Collocation areas (fpm) are not antisymmetric: each row solves its own pairs.
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n; ++i) {
    State rhs = State::Zero();
    const Vec<Dim> wi = w.col(i);
    const State Ui = p.U.col(i);
    Vec<Dim> A_sum = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = c.geom.area(k);
      const Real Anorm = A.norm();
      if (!(Anorm > 0)) continue;
      const Vec<Dim> nij = A / Anorm;
      const Vec<Dim> half = 0.5 * box.displacement(p.x.col(i), p.x.col(j));
      Prim qL, qR;
      face_states(c, i, j, half, qL, qR);
      const Vec<Dim> wij = motion.interface_velocity(i, j, nij);
      rhs -= State(Anorm * face_flux(qL, qR, nij, wij, gas, low_mach));
      A_sum += A;
    }
    if (minus_fi) {
      const Real An = A_sum.norm();
      if (An > 0) rhs += An * Model::ale_flux(Ui, Vec<Dim>(A_sum / An), wi, gas);
    }
    for (int v = 0; v < nvar; ++v) ydot[L.conserved(i, v)] += rhs[v];
  }
}

template <int Dim>
Real AdvectiveTerm<Dim>::particle_stable_dt(const TermContext<Dim>& c, const Real* y,
                                            Index i) const {
  // Advective/acoustic CFL on the particle spacing V_i^(1/d), with the speed relative to the
  // particle's own motion.
  const StateLayout<Dim>& L = c.layout;
  const IdealGas& gas = c.physics.gas;
  const Real V = L.moving ? y[L.volume(i)] : c.particles.volume[i];
  State U;
  for (int v = 0; v < nvar; ++v) U[v] = y[L.conserved(i, v)] / V;
  const auto q = Model::to_primitive(U, gas);
  if (!(q[0] > 0 && q[nvar - 1] > 0)) return std::numeric_limits<Real>::infinity();
  Vec<Dim> u = q.template segment<Dim>(1);
  if (c.scheme.transport != Transport::eulerian) u -= c.w.col(i);
  const Real s = u.norm() + gas.sound_speed(q[0], q[nvar - 1]);
  return std::pow(V, 1.0 / Dim) / s;
}

template <int Dim>
Real AdvectiveTerm<Dim>::stable_dt(const TermContext<Dim>& c, const Real* y) const {
  // min over particles; an inadmissible particle gives +inf, which leaves the minimum as it is
  Real dt = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < c.layout.n; ++i) dt = std::min(dt, particle_stable_dt(c, y, i));
  return dt;
}

template class AdvectiveTerm<2>;
template class AdvectiveTerm<3>;

}  // namespace mlsale
