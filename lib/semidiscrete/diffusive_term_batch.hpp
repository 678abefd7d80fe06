#pragma once
// The diffusive pair sum of DiffusiveTerm (diffusive_term.cpp) over a pair table (issue 24):
// the pairs i < j of the neighbour rows with their viscous areas A_ij, the compact flux's
// direction e = (x_j - x_i)/r and distance r (minimum image) stored once per Geometry::update,
// each row's signed pair ids and its area sum sum_j A_ij (F_i's term, Eq. 15). The interface
// flux D_ij . A_ij of docs/viscous.md is then computed once per pair by a kernel templated on
// the interface form (average or compact) and the viscosity law, four pairs in the lanes of
// GCC vector types in 2D (one lane in 3D), and gathered per row with the signs of Eq. 81.
// Internal to lib/semidiscrete; included by diffusive_term.cpp only.
//
// Same bits as the per-pair loop of DiffusiveTerm::add_pairs: every lane performs the IEEE
// operations of detail::compact_interface, detail::diffusive_flux and the contraction with A_ij
// in the same order (no FMA: neither the generic x86-64 build nor the AVX2 copy below enables
// it), the table holds the expressions that loop computed (the same Eigen expressions), and
// each row adds its pairs in the order of its neighbour row, zero-area entries included (they
// add +-0 and carry a non-finite flux, as before). tests/test_diffusive_batch.cpp compares the
// two paths byte for byte. A build with FMA (-march=native) would contract them differently.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/errors.hpp"
#include "semidiscrete/diffusive_flux.hpp"
#include "semidiscrete/geometry.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale::detail {

template <int Dim>
struct DiffusivePairTable {
  const void* geom = nullptr;  // the Geometry and its update count the table was built from
  long version = -1;
  Index n = 0;
  std::vector<std::int32_t> i, j;  // pair p: the neighbour entry (i, j > i), in row order
  // Per pair, each component contiguous over the pairs (as the lanes load them): the viscous
  // area A_ij, e = (x_j - x_i)/r and r = |x_j - x_i| (minimum image).
  Eigen::Matrix<Real, Eigen::Dynamic, Dim> A, e;
  std::vector<Real> r;
  // Row i's entries j != i in the order of its neighbour row: 2 p where (i, j) is pair p
  // (+D_p . A_p), 2 p + 1 where (j, i) is (-D_p . A_p: A_ij = -A_ji, Eq. 81).
  std::vector<Index> row_begin;
  std::vector<std::int32_t> row_entry;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> asum;  // sum_{j != i} A_ij, in row order
  // D_p . A_p per pair, one column per conserved variable
  Eigen::Matrix<Real, Eigen::Dynamic, Dim + 2> flux;
};

// Builds t from geom where geom has been updated since t was built (once per run on a fixed
// cloud). In parallel: count per row, prefix sums, fill per row.
template <int Dim>
void update_pair_table(DiffusivePairTable<Dim>& t, const Geometry<Dim>& geom,
                       const ParticleSet<Dim>& p, Index n) {
  if (t.geom == &geom && t.version == geom.updates() && t.n == n) return;
  const auto& nl = geom.neighbors();
  const Box<Dim>& box = geom.box();
  std::vector<Index> first(static_cast<std::size_t>(n) + 1, 0);
  t.row_begin.assign(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Index own = 0, entries = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      ++entries;
      if (j > i) ++own;
    }
    first[static_cast<std::size_t>(i) + 1] = own;
    t.row_begin[static_cast<std::size_t>(i) + 1] = entries;
  }
  for (Index i = 0; i < n; ++i) {
    first[static_cast<std::size_t>(i) + 1] += first[static_cast<std::size_t>(i)];
    t.row_begin[static_cast<std::size_t>(i) + 1] += t.row_begin[static_cast<std::size_t>(i)];
  }
  const Index np = first.back();
  if (2 * np + 1 > std::numeric_limits<std::int32_t>::max())
    throw Error("DiffusiveTerm: more than 2^30 neighbour pairs");
  t.i.resize(static_cast<std::size_t>(np));
  t.j.resize(static_cast<std::size_t>(np));
  t.A.resize(np, Dim);
  t.e.resize(np, Dim);
  t.r.resize(static_cast<std::size_t>(np));
  t.row_entry.resize(static_cast<std::size_t>(t.row_begin.back()));
  t.asum.resize(Dim, n);
  t.flux.resize(np, Dim + 2);
  // pair id of the entry k = (i, j > i); read by the rows j < i through the reverse entry
  std::vector<std::int32_t> pair_of(static_cast<std::size_t>(nl.pairs()), -1);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Index q = first[static_cast<std::size_t>(i)];
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j <= i) continue;
      pair_of[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(q);
      t.i[static_cast<std::size_t>(q)] = static_cast<std::int32_t>(i);
      t.j[static_cast<std::size_t>(q)] = static_cast<std::int32_t>(j);
      t.A.row(q) = geom.viscous_area(k).transpose();
      // detail::compact_interface's expressions
      const Vec<Dim> dx = box.displacement(p.x.col(i), p.x.col(j));
      const Real r = dx.norm();
      t.r[static_cast<std::size_t>(q)] = r;
      t.e.row(q) = (dx / r).transpose();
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
      A_sum += geom.viscous_area(k);
      const std::int32_t id = pair_of[static_cast<std::size_t>(j > i ? k : nl.reverse(k))];
      t.row_entry[static_cast<std::size_t>(e++)] = j > i ? 2 * id : 2 * id + 1;
    }
    t.asum.col(i) = A_sum;
  }
  t.geom = &geom;
  t.version = geom.updates();
  t.n = n;
}

// The lanes' helpers take vectors by value; they are inlined, so the vector ABI GCC notes
// (-Wpsabi) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
namespace diffusive_batch {

#define MLSALE_DLANES inline __attribute__((always_inline))

// Lanes of V: V = Real (one pair) or a GCC vector of four doubles (four pairs).
constexpr int W = 4;
typedef double vd __attribute__((vector_size(8 * W)));

template <class V>
struct Lanes;
template <>
struct Lanes<Real> {
  static constexpr int w = 1;
  static MLSALE_DLANES Real load(const Real* p) { return *p; }
  static MLSALE_DLANES void store(Real* p, Real x) { *p = x; }
  static MLSALE_DLANES Real gather(const Real* base, const std::int32_t* idx, int stride, int v) {
    return base[static_cast<Index>(stride) * idx[0] + v];
  }
  static MLSALE_DLANES Real sqrt(Real x) { return std::sqrt(x); }
};
template <>
struct Lanes<vd> {
  static constexpr int w = W;
  static MLSALE_DLANES vd load(const Real* p) {
    vd r;
    std::memcpy(&r, p, sizeof r);
    return r;
  }
  static MLSALE_DLANES void store(Real* p, vd x) { std::memcpy(p, &x, sizeof x); }
  static MLSALE_DLANES vd gather(const Real* base, const std::int32_t* idx, int stride, int v) {
    const Index s = stride;
    return vd{base[s * idx[0] + v], base[s * idx[1] + v], base[s * idx[2] + v],
              base[s * idx[3] + v]};
  }
  static MLSALE_DLANES vd sqrt(vd x) {
    vd r;
    for (int l = 0; l < W; ++l) r[l] = std::sqrt(x[l]);
    return r;
  }
};

template <int Dim>
struct Inputs {
  const Real* wv;     // (u, T) per particle, Dim + 1 each
  const Real* wgrad;  // d w_v / d x_a at v Dim + a, (Dim + 1) Dim each
  const Real* dflux;  // D(w_i, grad w_i) per particle, (Dim + 2) Dim each (average form)
  const std::int32_t* i;
  const std::int32_t* j;
  const Real* A[Dim];  // component a of pair q at A[a][q]
  const Real* e[Dim];
  const Real* r;
  ViscousCoefficients<Dim> vc;
  Real lambda_ratio;  // bulk_ratio - 2/3, as diffusive_flux forms it
  Real* out[Dim + 2];
};

// D_ij . A_ij of the pairs q .. q + w - 1 (w the lanes of V): detail::compact_interface and
// detail::diffusive_flux (heat = true) lane by lane, in their order of operations.
template <int Dim, class V, bool Compact, bool Sutherland>
MLSALE_DLANES void pair_flux(const Inputs<Dim>& in, Index q) {
  using L = Lanes<V>;
  constexpr int nw = Dim + 1, nvar = Dim + 2;
  const std::int32_t* ii = in.i + q;
  const std::int32_t* jj = in.j + q;
  V A[Dim];
  for (int a = 0; a < Dim; ++a) A[a] = L::load(in.A[a] + q);
  V D[nvar * Dim];
  if constexpr (!Compact) {
    // average: D_ij = 1/2 (D_i + D_j)
    for (int s = 0; s < nvar * Dim; ++s)
      D[s] =
          0.5 * (L::gather(in.dflux, ii, nvar * Dim, s) + L::gather(in.dflux, jj, nvar * Dim, s));
  } else {
    V e[Dim];
    for (int a = 0; a < Dim; ++a) e[a] = L::load(in.e[a] + q);
    const V r = L::load(in.r + q);
    V w[nw], G[nw * Dim];
    for (int v = 0; v < nw; ++v) {
      const V wi = L::gather(in.wv, ii, nw, v), wj = L::gather(in.wv, jj, nw, v);
      w[v] = 0.5 * (wi + wj);
      for (int a = 0; a < Dim; ++a)
        G[v * Dim + a] = 0.5 * (L::gather(in.wgrad, ii, nw * Dim, v * Dim + a) +
                                L::gather(in.wgrad, jj, nw * Dim, v * Dim + a));
      V ge = V{} + 0.0;
      for (int a = 0; a < Dim; ++a) ge = ge + G[v * Dim + a] * e[a];
      const V jump = (wj - wi) / r - ge;
      for (int a = 0; a < Dim; ++a) G[v * Dim + a] = G[v * Dim + a] + jump * e[a];
    }
    // diffusive_flux<Dim>(w, G, vc, heat = true, D)
    V mu;
    if constexpr (Sutherland) {
      const V rT = w[Dim] / in.vc.T_ref;
      mu = in.vc.mu * rT * L::sqrt(rT) * (in.vc.T_ref + in.vc.S) / (w[Dim] + in.vc.S);
    } else {
      mu = V{} + in.vc.mu;
    }
    const V lambda = mu * in.lambda_ratio;
    V div = V{} + 0.0;
    for (int a = 0; a < Dim; ++a) div = div + G[a * Dim + a];
    for (int a = 0; a < Dim; ++a) {
      D[0 * Dim + a] = V{} + 0.0;
      V work = V{} + 0.0;
      for (int b = 0; b < Dim; ++b) {
        V tau = mu * (G[b * Dim + a] + G[a * Dim + b]);
        if (a == b) tau = tau + lambda * div;
        D[(1 + b) * Dim + a] = tau;
        work = work + tau * w[b];
      }
      D[(nvar - 1) * Dim + a] = work + in.vc.cp_over_pr * mu * G[Dim * Dim + a];
    }
  }
  // the contraction with A_ij: r_v = 0 + sum_a D[v Dim + a] A_a
  for (int v = 0; v < nvar; ++v) {
    V s = V{} + 0.0;
    for (int a = 0; a < Dim; ++a) s = s + D[v * Dim + a] * A[a];
    L::store(in.out[v] + q, s);
  }
}

template <int Dim, bool Compact, bool Sutherland>
void pair_range(const Inputs<Dim>& in, Index q, Index end) {
  if constexpr (Dim == 2)
    for (; q + W <= end; q += W) pair_flux<Dim, vd, Compact, Sutherland>(in, q);
  for (; q < end; ++q) pair_flux<Dim, Real, Compact, Sutherland>(in, q);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define MLSALE_DBATCH_AVX2 1
// The same kernel compiled for AVX2 (the always-inline lanes above are inlined into it),
// chosen at run time: 4 lanes in one register instead of two SSE2 halves.
template <int Dim, bool Compact, bool Sutherland>
__attribute__((target("avx2"))) void pair_range_avx2(const Inputs<Dim>& in, Index q, Index end) {
  if constexpr (Dim == 2)
    for (; q + W <= end; q += W) pair_flux<Dim, vd, Compact, Sutherland>(in, q);
  for (; q < end; ++q) pair_flux<Dim, Real, Compact, Sutherland>(in, q);
}
#endif

template <int Dim, bool Compact, bool Sutherland>
void pairs(const Inputs<Dim>& in, Index begin, Index end) {
#ifdef MLSALE_DBATCH_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return pair_range_avx2<Dim, Compact, Sutherland>(in, begin, end);
#endif
  pair_range<Dim, Compact, Sutherland>(in, begin, end);
}

}  // namespace diffusive_batch

// grad w_i = sum_{j != i} (w_j - w_i) g_ij (Eq. 97) of DiffusiveTerm::prepare, with the sums in
// the same order (the same bits): plain arrays and the row's w_i held in registers.
template <int Dim>
void viscous_gradients(const NeighborList<Dim>& nl, const Real* vg, const Real* wv, Real* wgrad,
                       Index n) {
  constexpr int nw = Dim + 1;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Real wi[nw], g[nw * Dim];
    for (int v = 0; v < nw; ++v) wi[v] = wv[nw * i + v];
    for (int s = 0; s < nw * Dim; ++s) g[s] = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Real* wj = wv + nw * j;
      const Real* gk = vg + Dim * k;
      for (int v = 0; v < nw; ++v) {
        const Real d = wj[v] - wi[v];
        for (int a = 0; a < Dim; ++a) g[v * Dim + a] += d * gk[a];
      }
    }
    for (int s = 0; s < nw * Dim; ++s) wgrad[nw * Dim * i + s] = g[s];
  }
}

// The pair sum of DiffusiveTerm::add_pairs for antisymmetric areas over the table t (built by
// update_pair_table): sum_j D_ij . A_ij [- D_i . sum_j A_ij] into the V U block of ydot.
// dflux: D(w_i, grad w_i) per particle (read for the average form and g_minus_fi).
template <int Dim, class Layout>
void add_pairs_table(DiffusivePairTable<Dim>& t, const ViscousCoefficients<Dim>& vc, bool compact,
                     bool minus_fi, const Real* wv, const Real* wgrad, const Real* dflux,
                     const Layout& L, Real* ydot) {
  namespace B = diffusive_batch;
  constexpr int nvar = Dim + 2;
  const Index np = static_cast<Index>(t.i.size());
  B::Inputs<Dim> in{wv, wgrad, dflux,      t.i.data(), t.j.data(),
                    {}, {},    t.r.data(), vc,         vc.bulk_ratio - 2.0 / 3.0,
                    {}};
  for (int a = 0; a < Dim; ++a) {
    in.A[a] = t.A.col(a).data();
    in.e[a] = t.e.col(a).data();
  }
  for (int v = 0; v < nvar; ++v) in.out[v] = t.flux.col(v).data();
  // The scheme's choices resolved once, outside the pair loop.
  auto run = compact ? (vc.sutherland ? &B::pairs<Dim, true, true> : &B::pairs<Dim, true, false>)
                     : (vc.sutherland ? &B::pairs<Dim, false, true> : &B::pairs<Dim, false, false>);
#pragma omp parallel
  {
    // Static contiguous chunks of whole batches: the same fluxes on any thread count.
    const Index nt = omp_get_num_threads(), id = omp_get_thread_num();
    const Index nb = (np + B::W - 1) / B::W;
    const Index b0 = nb * id / nt, b1 = nb * (id + 1) / nt;
    run(in, std::min(np, b0 * B::W), std::min(np, b1 * B::W));
  }
  const Index n = t.n;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Real rhs[nvar] = {};
    for (Index e = t.row_begin[static_cast<std::size_t>(i)];
         e < t.row_begin[static_cast<std::size_t>(i) + 1]; ++e) {
      // rhs - D.A and rhs + (-D.A) are the same IEEE operation
      const std::int32_t id = t.row_entry[static_cast<std::size_t>(e)];
      const Real sign = (id & 1) ? -1.0 : 1.0;
      for (int v = 0; v < nvar; ++v) rhs[v] += sign * t.flux(id >> 1, v);
    }
    if (minus_fi) {
      const Real* Di = dflux + static_cast<Index>(nvar * Dim) * i;
      for (int v = 0; v < nvar; ++v) {
        Real s = 0;
        for (int a = 0; a < Dim; ++a) s += Di[v * Dim + a] * t.asum(a, i);
        rhs[v] -= s;
      }
    }
    for (int v = 0; v < nvar; ++v) ydot[L.conserved(i, v)] += rhs[v];
  }
}

}  // namespace mlsale::detail
