#include "semidiscrete/area_correction.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "linalg/pcg.hpp"

namespace mlsale {

template <int Dim>
void AreaCorrection<Dim>::apply_operator(const Multipliers& lam, Multipliers& out) const {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  out.setZero(nm, n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!on_[i]) continue;
    const Mat L_i = Eigen::Map<const Mat>(lam.col(i).data());
    Mat c = Mat::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || !active_[k]) continue;
      Mat L = L_i;
      if (on_[j]) L += Eigen::Map<const Mat>(lam.col(j).data());
      const Vec<Dim> r = r_.col(k);
      c += 0.5 * (L * r) * r.transpose();  // delta_ij r_ij^T
    }
    out.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(c.data());
  }
}

template <int Dim>
Vec<Dim> AreaCorrection<Dim>::pair_delta(const Eigen::MatrixXd& lam, Index i, Index j,
                                         Index k) const {
  // Summed so that row j gets exactly the negated bits: L r_ji = -(L r_ij), and the closure part
  // is one difference, l_j - l_i = -(l_i - l_j).
  Mat L = Mat::Zero();
  if (on_[i]) L += Eigen::Map<const Mat>(lam.col(i).data());
  if (on_[j]) L += Eigen::Map<const Mat>(lam.col(j).data());
  Vec<Dim> d = L * r_.col(k);
  if (closed_[i] || closed_[j]) {
    const Vec<Dim> li =
        closed_[i] ? Vec<Dim>(lam.col(i).template segment<Dim>(nm)) : Vec<Dim>::Zero();
    const Vec<Dim> lj =
        closed_[j] ? Vec<Dim>(lam.col(j).template segment<Dim>(nm)) : Vec<Dim>::Zero();
    d += li - lj;
  }
  return 0.5 * d;
}

template <int Dim>
void AreaCorrection<Dim>::apply_operator_closed(const Eigen::MatrixXd& lam,
                                                Eigen::MatrixXd& out) const {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  out.setZero(nm + Dim, n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!on_[i] && !closed_[i]) continue;
    Mat c = Mat::Zero();
    Vec<Dim> z = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || !active_[k]) continue;
      const Vec<Dim> d = pair_delta(lam, i, j, k);
      c += d * r_.col(k).transpose();
      z += d;
    }
    if (on_[i])
      out.col(i).template head<nm>() = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(c.data());
    if (closed_[i]) out.col(i).template segment<Dim>(nm) = z;
  }
}

namespace {

// The closed row's own block of the Eq. 81 correction system, inverted for the block-Jacobi
// preconditioner: delta_ij = 1/2 (L_i r + l_i) for the row's own multipliers, so
// d(first moment)/dL_i = R (x) I, d(first moment)/dl_i = l (1/2 sum r)^T, d(sum)/dL_i = L rs,
// d(sum)/dl_i = deg I. Built column by column from unit multipliers; an inactive multiplier
// (a row that is not constrained or not closed) keeps its identity column.
template <int Dim>
Eigen::MatrixXd closed_block_inverse(bool on, bool closed, const Eigen::Matrix<Real, Dim, Dim>& R,
                                     const Vec<Dim>& rs, Real deg) {
  using Mat = Eigen::Matrix<Real, Dim, Dim>;
  constexpr int nm = Dim * Dim;
  constexpr int nr = nm + Dim;
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(nr, nr);
  for (int c = 0; c < nr; ++c) {
    const bool active = c < nm ? on : closed;
    if (!active) continue;
    Mat L = Mat::Zero();
    Vec<Dim> l = Vec<Dim>::Zero();
    if (c < nm)
      L.data()[c] = 1;
    else
      l[c - nm] = 1;
    const Mat first = L * R + l * rs.transpose();
    const Vec<Dim> zero = L * rs + deg * l;
    Eigen::VectorXd col = Eigen::VectorXd::Zero(nr);
    if (on) col.head(nm) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(first.data());
    if (closed) col.segment(nm, Dim) = zero;
    B.col(c) = col;
  }
  return B.ldlt().solve(Eigen::MatrixXd::Identity(nr, nr));
}

// Labels the connected parts of the graph of the pairs k with pair[k] set, over the rows with
// row[i] set (every row when row is empty); other rows get -1. Returns the number of parts.
template <int Dim>
Index label_components(const NeighborList<Dim>& nl, const std::vector<char>& pair,
                       const std::vector<char>& row, std::vector<Index>& comp) {
  const Index n = nl.size();
  comp.assign(static_cast<std::size_t>(n), -1);
  std::vector<Index> stack;
  Index ncomp = 0;
  for (Index s = 0; s < n; ++s) {
    if (comp[s] >= 0 || !(row.empty() || row[s])) continue;
    comp[s] = ncomp;
    stack.assign(1, s);
    while (!stack.empty()) {
      const Index i = stack.back();
      stack.pop_back();
      for (Index k = nl.begin(i); k < nl.end(i); ++k)
        if (pair[k] && comp[nl.neighbor(k)] < 0) {
          comp[nl.neighbor(k)] = ncomp;
          stack.push_back(nl.neighbor(k));
        }
    }
    ++ncomp;
  }
  return ncomp;
}

// Removes each part's mean from the columns of b of the rows in a part (comp >= 0).
template <class Field>
void remove_component_means(const std::vector<Index>& comp, Index ncomp, Field&& b) {
  const Index n = static_cast<Index>(comp.size());
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(b.rows(), ncomp);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(ncomp);
  for (Index i = 0; i < n; ++i)
    if (comp[i] >= 0) {
      mean.col(comp[i]) += b.col(i);
      count[comp[i]] += 1;
    }
  for (Index i = 0; i < n; ++i)
    if (comp[i] >= 0) b.col(i) -= mean.col(comp[i]) / count[comp[i]];
}

}  // namespace

// Step 1: one pass over the Eq. 81 areas that marks the live pairs, stores r_ij, and builds the
// right-hand side (the first-moment defect E_i = 2 V_i I - sum_j A_ij r_ij^T - 2 B_i of Eq. 15's
// linear consistency, and -(sum_j A_ij + boundary_sum_i) on closed rows) and the block-Jacobi
// preconditioner, the row's own block. Without the closure it is (1/2) sum_j r r^T acting on
// each row of L_i, one Dim x Dim inverse per row; with it, the (nm + Dim)^2 block of L_i and l_i
// together, inverted densely.
template <int Dim>
typename AreaCorrection<Dim>::Scan AreaCorrection<Dim>::assemble(
    const Box<Dim>& box, const Field& x, const Eigen::VectorXd& volume,
    const Multipliers& boundary_moment, const Field& area, const Field& boundary_sum, bool closing,
    Eigen::MatrixXd& b, Eigen::MatrixXd& block_inv) {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  const int nr = nm + (closing ? Dim : 0);
  b.resize(nr, n);
  block_inv.resize(closing ? nr * nr : nm, n);  // R^-1 (Dim x Dim = nm) or the block^-1
  double defect = 0, zdefect = 0;
  Real amax = 0;
  const Real d_exp = static_cast<Real>(Dim - 1) / Dim;
#pragma omp parallel for schedule(static) reduction(max : defect, zdefect, amax)
  for (Index i = 0; i < n; ++i) {
    Mat M = Mat::Zero(), R = Mat::Zero();
    Vec<Dim> S = Vec<Dim>::Zero(), rs = Vec<Dim>::Zero();
    Real deg = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      const Real an = area.col(k).norm();
      amax = std::max(amax, an);
      if (j == i || !(an > 0)) continue;
      live_[k] = 1;
      r_.col(k) = box.displacement(x.col(i), x.col(j));
      M += area.col(k) * r_.col(k).transpose();
      S += area.col(k);
      // a pair outside the rows a second pass may change keeps its area (apply's `rows`)
      active_[k] = rows_.empty() || (rows_[i] && rows_[j]);
      if (!active_[k]) continue;
      R += 0.5 * r_.col(k) * r_.col(k).transpose();
      rs += 0.5 * r_.col(k);
      deg += 0.5;
    }
    Mat E = 2 * volume[i] * Mat::Identity() - M;
    if (boundary_moment.cols() == n) E -= 2 * Eigen::Map<const Mat>(boundary_moment.col(i).data());
    if (boundary_sum.cols() == n) S += boundary_sum.col(i);
    Mat Ri = Mat::Identity();
    if (on_[i]) {
      defect = std::max(defect, E.norm() / volume[i]);
      Ri = R.ldlt().solve(Mat::Identity());
    }
    b.col(i).setZero();
    if (on_[i])
      b.col(i).template head<nm>() = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(E.data());
    if (!closing) {
      block_inv.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(Ri.data());
      continue;
    }
    if (closed_[i]) {
      b.col(i).template segment<Dim>(nm) = -S;
      zdefect = std::max(zdefect, S.norm() / std::pow(volume[i], d_exp));
    }
    const Eigen::MatrixXd Binv =
        closed_block_inverse<Dim>(on_[i] != 0, closed_[i] != 0, R, rs, deg);
    block_inv.col(i) = Eigen::Map<const Eigen::VectorXd>(Binv.data(), nr * nr);
  }
  Scan scan;
  scan.defect = defect;
  scan.zdefect = zdefect;
  scan.amax = amax;
  return scan;
}

// Step 1b (every row constrained and closed): the right-hand side is made orthogonal to the
// null space of the system (area_correction.hpp). For any quadratic f in the walled
// coordinates (Dim components), the multipliers L_i = 1/2 grad f(x_i), l_i = f(x_i) change no
// area: the trapezoidal rule (L_i + L_j) r_ij = f(x_j) - f(x_i) is exact for it. The constant f
// pair with the closure rows' mean, which is round-off (antisymmetric areas and a closed
// boundary, sum_i B_i = sum_q w_q n_q) and is removed as in AreaClosure. The linear and
// quadratic f give the discrete divergence theorem for linear and quadratic functions, which the
// data meet only approximately (jittered volumes, the MLS interpolation error of a quadratic at
// the wall points): their defects go into the first-moment targets alone, 2 V_i I -> 2 V_i
// (I + D_i), D_i = sum_m c_m L^m_i in the span of those modes' L parts, so the closure, and with
// it the conservation, stays exact. c from the small Gram system G c = -p, G_mm' =
// sum_i 2 V_i L^m_i : L^m'_i, p_m = <b, mode m>.
template <int Dim>
void AreaCorrection<Dim>::make_compatible(const Box<Dim>& box, const Field& x,
                                          const Eigen::VectorXd& volume, Eigen::MatrixXd& b) {
  const Index n = nl_->size();
  const Vec<Dim> mean = b.block(nm, 0, Dim, n).rowwise().sum() / static_cast<Real>(n);
  b.block(nm, 0, Dim, n).colwise() -= mean;
  std::vector<int> walled;
  for (int c = 0; c < Dim; ++c)
    if (!box.periodic[c]) walled.push_back(c);
  if (walled.empty()) return;
  // Monomials of degree 1 and 2 in the walled coordinates, centred and scaled.
  std::vector<std::pair<int, int>> mono;  // (c, -1): x_c; (c, d): x_c x_d
  for (int c : walled) mono.emplace_back(c, -1);
  for (std::size_t u = 0; u < walled.size(); ++u)
    for (std::size_t v = u; v < walled.size(); ++v) mono.emplace_back(walled[u], walled[v]);
  const int nmode = static_cast<int>(mono.size()) * Dim;
  const Vec<Dim> centre = x.rowwise().mean();
  Real scale = 0;
  for (Index i = 0; i < n; ++i) scale = std::max(scale, (x.col(i) - centre).norm());
  if (!(scale > 0)) return;
  // Mode m = (component a, monomial) at row i: L = 1/2 e_a grad f^T, l = f e_a.
  auto mode = [&](int m, Index i, Mat& L, Vec<Dim>& l) {
    const int a = m % Dim;
    const auto [c, d] = mono[static_cast<std::size_t>(m / Dim)];
    const Vec<Dim> xt = (x.col(i) - centre) / scale;
    Vec<Dim> g = Vec<Dim>::Zero();
    Real f;
    if (d < 0) {
      f = xt[c];
      g[c] = 1 / scale;
    } else {
      f = xt[c] * xt[d];
      g[c] += xt[d] / scale;
      g[d] += xt[c] / scale;
    }
    L.setZero();
    L.row(a) = 0.5 * g.transpose();
    l.setZero();
    l[a] = f;
  };
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nmode, nmode);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(nmode);
  std::vector<Mat> Ls(static_cast<std::size_t>(nmode));
  Vec<Dim> l;
  for (Index i = 0; i < n; ++i) {
    const Mat E = Eigen::Map<const Mat>(b.col(i).data());
    const Vec<Dim> z = b.col(i).template segment<Dim>(nm);
    for (int m = 0; m < nmode; ++m) {
      mode(m, i, Ls[static_cast<std::size_t>(m)], l);
      p[m] += (E.array() * Ls[static_cast<std::size_t>(m)].array()).sum() + z.dot(l);
    }
    for (int m = 0; m < nmode; ++m)
      for (int m2 = 0; m2 < nmode; ++m2)
        G(m, m2) +=
            2 * volume[i] *
            (Ls[static_cast<std::size_t>(m)].array() * Ls[static_cast<std::size_t>(m2)].array())
                .sum();
  }
  const Eigen::VectorXd cm = G.ldlt().solve(-p);
  double worst = 0;
  for (Index i = 0; i < n; ++i) {
    Mat D = Mat::Zero();
    for (int m = 0; m < nmode; ++m) {
      Mat L;
      mode(m, i, L, l);
      D += cm[m] * L;
    }
    const Mat Ei = Eigen::Map<const Mat>(b.col(i).data()) + 2 * volume[i] * D;
    b.col(i).template head<nm>() = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(Ei.data());
    target_shift_.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(D.data());
    worst = std::max(worst, D.cwiseAbs().maxCoeff());
  }
  stats_.compatibility = worst;
}

// Step 2: preconditioned conjugate gradients for the multipliers L_i (and l_i on closed rows),
// from zero, not from the last solve: the areas stay a function of the positions and volumes
// alone, so a restarted run repeats the bits of an uninterrupted one (cli_restart). Throws when
// the cloud is too irregular for the correction to reach the tolerance.
template <int Dim>
void AreaCorrection<Dim>::solve_multipliers(const Eigen::MatrixXd& b,
                                            const Eigen::MatrixXd& block_inv, bool closing,
                                            const Scan& scan, Eigen::MatrixXd& lam) {
  const Index n = nl_->size();
  const int nr = nm + (closing ? Dim : 0);
  PcgResult cg;
  if (!closing) {
    Multipliers bm = b, lm = Multipliers::Zero(nm, n);
    auto precondition = [&](const Multipliers& r, Multipliers& z) {
      z.resize(nm, n);
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i) {
        const Mat Ri = Eigen::Map<const Mat>(block_inv.col(i).data());
        const Mat Zi = Eigen::Map<const Mat>(r.col(i).data()) * Ri;  // L_i -> L_i R
        z.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(Zi.data());
      }
    };
    auto op = [&](const Multipliers& l, Multipliers& out) { apply_operator(l, out); };
    cg = pcg(op, precondition, bm, lm, tolerance, max_iterations);
    lam = lm;
  } else {
    auto precondition = [&](const Eigen::MatrixXd& r, Eigen::MatrixXd& z) {
      z.resize(nr, n);
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i)
        z.col(i) = Eigen::Map<const Eigen::MatrixXd>(block_inv.col(i).data(), nr, nr) * r.col(i);
    };
    auto op = [&](const Eigen::MatrixXd& l, Eigen::MatrixXd& out) {
      apply_operator_closed(l, out);
    };
    cg = pcg(op, precondition, b, lam, tolerance,
             rows_.empty() ? max_iterations : close_rows_max_iterations);
  }
  stats_.iterations = cg.iterations;
  if (!cg.converged) {
    std::ostringstream msg;
    msg << "scheme.area or scheme.viscous_area = consistent, consistent_conservative, "
           "consistent_walls, "
           "consistent_walls_closed or consistent_closed: the "
           "area-correction system did not converge ("
        << cg.iterations << " CG iterations, residual " << cg.relative_residual
        << " of the right-hand side; largest first-moment defect " << scan.defect;
    if (closing) msg << ", largest zeroth-moment defect of the closed rows " << scan.zdefect;
    msg << "); the cloud is too irregular for this correction, use scheme.area = "
        << (rows_.empty() ? "antisymmetric" : "consistent (not conservative at walls)");
    throw GeometryError(msg.str());
  }
}

// Step 3: delta_ij from the multipliers, added to the Eq. 81 areas: the same bits, negated, in
// row j (r_ji = -r_ij exactly), so the corrected areas stay antisymmetric and the pair sum
// conservative. The same pass gathers the statistics after the correction: the remaining
// first-moment defect (the check that the solve did its job), the reversed pairs before and
// after, and the largest change relative to the largest area.
template <int Dim>
void AreaCorrection<Dim>::apply_multipliers(const Eigen::VectorXd& volume,
                                            const Multipliers& boundary_moment,
                                            const Field& boundary_sum, bool solved,
                                            const Eigen::MatrixXd& lam, Real amax, Field& area) {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  double change = 0, after = 0, zafter = 0;
  long rev0 = 0, rev1 = 0;
  const Real d_exp = static_cast<Real>(Dim - 1) / Dim;
#pragma omp parallel for schedule(static) reduction(max : change, after, zafter) \
    reduction(+ : rev0, rev1)
  for (Index i = 0; i < n; ++i) {
    Mat M = Mat::Zero();
    Vec<Dim> S = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || !live_[k]) continue;
      if (area.col(k).dot(r_.col(k)) < 0) ++rev0;
      if (solved && active_[k] && (on_[i] || on_[j] || closed_[i] || closed_[j])) {
        const Vec<Dim> d = pair_delta(lam, i, j, k);
        area.col(k) += d;
        change = std::max(change, d.norm());
      }
      if (area.col(k).dot(r_.col(k)) < 0) ++rev1;
      M += area.col(k) * r_.col(k).transpose();
      S += area.col(k);
    }
    if (closed_[i] && boundary_sum.cols() == n)
      zafter = std::max(zafter, (S + boundary_sum.col(i)).norm() / std::pow(volume[i], d_exp));
    if (on_[i]) {
      Mat E = 2 * volume[i] * Mat::Identity() - M;
      if (target_shift_.cols() == n)
        E += 2 * volume[i] * Eigen::Map<const Mat>(target_shift_.col(i).data());
      if (boundary_moment.cols() == n)
        E -= 2 * Eigen::Map<const Mat>(boundary_moment.col(i).data());
      after = std::max(after, E.norm() / volume[i]);
    }
  }
  stats_.defect_after = after;
  stats_.closure_after = zafter;
  stats_.reversed_before = rev0;
  stats_.reversed_after = rev1;
  stats_.max_relative_change = amax > 0 ? change / amax : 0;
}

template <int Dim>
void AreaCorrection<Dim>::apply(
    const NeighborList<Dim>& nl, const Box<Dim>& box,
    const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x, const Eigen::VectorXd& volume,
    const std::vector<char>& constrained,
    const Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic>& boundary_moment,
    Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area, const std::vector<char>& closed,
    const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum) {
  nl_ = &nl;
  on_ = constrained;
  const Index n = nl.size();
  const bool closing = std::any_of(closed.begin(), closed.end(), [](char c) { return c != 0; });
  closed_ = closing ? closed : std::vector<char>(static_cast<std::size_t>(n), 0);
  const int nr = nm + (closing ? Dim : 0);
  r_.resize(Dim, nl.pairs());
  live_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  active_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  rows_.clear();
  stats_.closure_before = stats_.closure_after = 0;
  stats_.closed_rows = 0;
  const bool all = closing && std::all_of(on_.begin(), on_.end(), [](char c) { return c != 0; }) &&
                   std::all_of(closed_.begin(), closed_.end(), [](char c) { return c != 0; });
  Eigen::MatrixXd b, block_inv;
  const Scan scan =
      assemble(box, x, volume, boundary_moment, area, boundary_sum, closing, b, block_inv);
  ++stats_.solves;
  stats_.defect_before = scan.defect;
  stats_.iterations = 0;
  target_shift_.resize(nm, 0);
  stats_.compatibility = 0;
  if (all) {
    target_shift_.setZero(nm, n);
    make_compatible(box, x, volume, b);
  }

  const double bnorm = b.norm();
  const double bscale = 2 * volume.maxCoeff() * std::sqrt(static_cast<double>(n));
  const bool solve = bnorm > 1e-13 * bscale;  // lattices: the defect is round-off
  Eigen::MatrixXd lam = Eigen::MatrixXd::Zero(nr, n);
  if (solve) solve_multipliers(b, block_inv, closing, scan, lam);
  apply_multipliers(volume, boundary_moment, boundary_sum, solve, lam, scan.amax, area);
}

// consistent_conservative's second pass (Geometry::build_areas): the rows `rows` whose areas and
// boundary term do not sum to zero after the consistent correction, and one layer of neighbours,
// are closed, their first moments kept where they are constrained, by changes on the pairs
// between two of those rows only, so every other row keeps its areas bit for bit (the Sod tube's
// interior, where the waves run). Each connected part of those rows must carry a zero net
// defect: exact where the rows outside are closed and the part's own divergence theorem holds
// (the box lattices: one ring along the walls; a wall band of the periodic strip); otherwise
// the part's mean is left, and reported by closure_after.
template <int Dim>
void AreaCorrection<Dim>::close_rows(const NeighborList<Dim>& nl, const Box<Dim>& box,
                                     const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                     const Eigen::VectorXd& volume,
                                     const std::vector<char>& constrained,
                                     const std::vector<char>& rows,
                                     const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum,
                                     Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area) {
  const AreaCorrectionStats first = stats_;
  nl_ = &nl;
  const Index n = nl.size();
  rows_ = rows;
  closed_ = rows;
  on_.assign(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i) on_[i] = constrained[i] && rows[i];
  r_.resize(Dim, nl.pairs());
  live_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  active_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  Eigen::MatrixXd b, block_inv;
  const Multipliers no_moment;
  const Scan scan = assemble(box, x, volume, no_moment, area, boundary_sum, true, b, block_inv);
  // The constant l of each connected part changes no area: remove each part's mean.
  std::vector<Index> comp;
  const Index ncomp = label_components(nl, active_, rows, comp);
  remove_component_means(comp, ncomp, b.block(nm, 0, Dim, n));
  target_shift_.resize(nm, 0);
  ++stats_.solves;
  Eigen::MatrixXd lam = Eigen::MatrixXd::Zero(nm + Dim, n);
  solve_multipliers(b, block_inv, true, scan, lam);
  const int it = stats_.iterations;
  apply_multipliers(volume, no_moment, boundary_sum, true, lam, scan.amax, area);
  rows_.clear();
  stats_.iterations = first.iterations + it;
  stats_.defect_before = first.defect_before;
  stats_.reversed_before = first.reversed_before;
  stats_.max_relative_change = std::max(first.max_relative_change, stats_.max_relative_change);
  stats_.closure_before = scan.zdefect;
  stats_.closed_rows = std::count(rows.begin(), rows.end(), 1);
  stats_.components = ncomp;
  // the first moments of the constrained rows the pass left out (they keep the first pass's)
  stats_.defect_after = std::max(first.defect_after, stats_.defect_after);
}

template class AreaCorrection<2>;
template class AreaCorrection<3>;

template <int Dim>
void AreaClosure<Dim>::laplacian(const Field& l, Field& out) const {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  out.resize(Dim, n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> s = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      if (live_[k]) s += l.col(i) - l.col(nl.neighbor(k));
    out.col(i) = s;
  }
}

// Step 1: the right-hand side b_i = -(sum_j A_ij + B_i), the zeroth-moment defect of the Eq. 81
// areas with the boundary term, and the degrees (the diagonal of the graph Laplacian, the Jacobi
// preconditioner). A live pair is one with a nonzero area in both rows (the areas are
// antisymmetric).
template <int Dim>
typename AreaClosure<Dim>::Scan AreaClosure<Dim>::assemble(const Eigen::VectorXd& volume,
                                                           const Field& boundary_sum,
                                                           const Field& area, Field& b,
                                                           Eigen::VectorXd& degree) {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  b.resize(Dim, n);
  degree.resize(n);
  const Real d_exp = static_cast<Real>(Dim - 1) / Dim;
  double defect = 0;
  Real amax = 0;
#pragma omp parallel for schedule(static) reduction(max : defect, amax)
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> S = Vec<Dim>::Zero();
    Real deg = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Real an = area.col(k).norm();
      amax = std::max(amax, an);
      if (nl.neighbor(k) == i || !(an > 0)) continue;
      live_[k] = 1;
      S += area.col(k);
      deg += 1;
    }
    if (boundary_sum.cols() == n) S += boundary_sum.col(i);
    b.col(i) = -S;
    degree[i] = deg > 0 ? deg : 1;
    defect = std::max(defect, S.norm() / std::pow(volume[i], d_exp));
  }
  Scan scan;
  scan.defect = defect;
  scan.amax = amax;
  return scan;
}

// Step 2: the Laplacian cannot reach the constants of each connected component of the pair
// graph. On one component the defects sum to zero up to round-off. A cloud torn apart (a
// Lagrangian or ALE rarefaction: the ALE Sod tube) has several; a part that lacks the face
// across its tear keeps its net defect, spread evenly over its rows. Without this projection CG
// diverged.
template <int Dim>
void AreaClosure<Dim>::project_components(Field& b) {
  std::vector<Index> comp;
  const Index ncomp = label_components(*nl_, live_, {}, comp);
  remove_component_means(comp, ncomp, b);
  stats_.components = ncomp;
}

// Step 3: Jacobi-preconditioned conjugate gradients on the graph Laplacian
// sum_j (l_i - l_j) = b_i, from zero, as AreaCorrection: restarts repeat the bits.
template <int Dim>
void AreaClosure<Dim>::solve_multipliers(const Field& b, const Eigen::VectorXd& degree,
                                         double defect, Field& lam) {
  auto precondition = [&](const Field& r, Field& z) {
    z = r.array().rowwise() / degree.transpose().array();
  };
  auto apply_laplacian = [&](const Field& l, Field& out) { laplacian(l, out); };
  const PcgResult cg = pcg(apply_laplacian, precondition, b, lam, tolerance, max_iterations);
  stats_.iterations = cg.iterations;
  if (!cg.converged) {
    std::ostringstream msg;
    msg << "scheme.area = closed: the area-closure system did not converge (" << cg.iterations
        << " CG iterations, residual " << cg.relative_residual
        << " of the right-hand side; largest zeroth-moment defect " << defect
        << "); the neighbour graph may be disconnected, use scheme.area = antisymmetric";
    throw GeometryError(msg.str());
  }
}

// Step 4: delta_ij = l_i - l_j added to the Eq. 81 areas: the same bits, negated, in row j, so
// the closed areas stay antisymmetric. The same pass measures the zeroth-moment defect left
// (the check that the solve closed every row) and the largest change relative to the largest
// area.
template <int Dim>
void AreaClosure<Dim>::apply_multipliers(const Eigen::VectorXd& volume, const Field& boundary_sum,
                                         bool solved, const Field& lam, Real amax, Field& area) {
  const NeighborList<Dim>& nl = *nl_;
  const Index n = nl.size();
  const Real d_exp = static_cast<Real>(Dim - 1) / Dim;
  double change = 0, after = 0;
#pragma omp parallel for schedule(static) reduction(max : change, after)
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> S = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      if (!live_[k]) continue;
      if (solved) {
        const Vec<Dim> d = lam.col(i) - lam.col(nl.neighbor(k));
        area.col(k) += d;
        change = std::max(change, d.norm());
      }
      S += area.col(k);
    }
    if (boundary_sum.cols() == n) S += boundary_sum.col(i);
    after = std::max(after, S.norm() / std::pow(volume[i], d_exp));
  }
  stats_.defect_after = after;
  stats_.max_relative_change = amax > 0 ? change / amax : 0;
}

template <int Dim>
void AreaClosure<Dim>::apply(const NeighborList<Dim>& nl, const Eigen::VectorXd& volume,
                             const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum,
                             Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area) {
  nl_ = &nl;
  const Index n = nl.size();
  live_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  Field b;
  Eigen::VectorXd degree;
  const Scan scan = assemble(volume, boundary_sum, area, b, degree);
  project_components(b);
  ++stats_.solves;
  stats_.defect_before = scan.defect;
  stats_.iterations = 0;

  Field lam = Field::Zero(Dim, n);
  const double bnorm = b.norm();
  const double bscale = scan.amax * std::sqrt(static_cast<double>(n));
  const bool solve = bnorm > 1e-13 * bscale;  // lattices: the defect is round-off
  if (solve) solve_multipliers(b, degree, scan.defect, lam);
  apply_multipliers(volume, boundary_sum, solve, lam, scan.amax, area);
}

template class AreaClosure<2>;
template class AreaClosure<3>;

// WallSpreadCorrection (area_correction.hpp): one sparse least-norm problem. Unknowns: delta_ij
// (Dim per pair of two band rows) and u_a = w_q (beta_a - N_a) (one per support entry of a
// no-slip point; area-like, so both kinds weigh alike). Constraints, per band row i: the closure
// sum_j A_ij + sum_q w_q beta_iq n_q = 0 (Dim) and, where the first moment is kept (wall rows
// and the band rows `consistent` constrained), sum_j A_ij r_ij^T + 2 sum_q w_q beta_iq n_q
// (x_q - x_i)^T = 2 V_i I (Dim^2, scaled by V_i^(-1/Dim) to the closure's units); per no-slip
// point: sum_a u_a = 0. The change is C^T lam with (C C^T) lam = b.
template <int Dim>
void WallSpreadCorrection<Dim>::apply(const NeighborList<Dim>& nl, const Box<Dim>& box,
                                      const Field& x, const Eigen::VectorXd& volume,
                                      const Boundary<Dim>& boundary,
                                      const std::vector<Index>& bq_offsets,
                                      const std::vector<Index>& bq_index,
                                      const std::vector<char>& constrained, Field& area,
                                      std::vector<Real>& spread) {
  using Mat = Eigen::Matrix<Real, Dim, Dim>;
  constexpr int nc = Dim + Dim * Dim;
  const Index n = nl.size();
  const Index nq = boundary.size();
  stats_ = AreaCorrectionStats{};
  auto no_slip = [&](Index q) {
    return boundary.conditions[boundary.condition[q]].type == BoundaryType::no_slip_wall;
  };
  std::vector<char> wall_row(static_cast<std::size_t>(n), 0);
  for (Index q = 0; q < nq; ++q)
    if (no_slip(q))
      for (Index a = bq_offsets[q]; a < bq_offsets[q + 1]; ++a) wall_row[bq_index[a]] = 1;
  std::vector<char> band = wall_row;
  for (Index i = 0; i < n; ++i)
    if (wall_row[i])
      for (Index k = nl.begin(i); k < nl.end(i); ++k) band[nl.neighbor(k)] = 1;
  std::vector<Index> row_of(static_cast<std::size_t>(n), -1),
      q_of(static_cast<std::size_t>(nq), -1);
  Index nr = 0, nwq = 0;
  for (Index i = 0; i < n; ++i)
    if (band[i]) row_of[i] = nr++;
  for (Index q = 0; q < nq; ++q)
    if (no_slip(q)) q_of[q] = nwq++;
  if (nr == 0) return;
  std::vector<char> moment(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i) moment[i] = band[i] && (wall_row[i] || constrained[i]);
  Eigen::VectorXd scale(n);
  for (Index i = 0; i < n; ++i) scale[i] = std::pow(volume[i], -1.0 / Dim);
  Real amax = 0;
  for (Index k = 0; k < area.cols(); ++k) amax = std::max(amax, area.col(k).norm());
  const Real d_exp = static_cast<Real>(Dim - 1) / Dim;

  // The band's defects with the current areas and spreading weights: b (scaled) and the
  // statistics' largest closure and first-moment defects.
  auto defects = [&](Eigen::VectorXd& b, double& zmax, double& mmax) {
    b.setZero(nr * nc + nwq);
    Field bs = Field::Zero(Dim, n);
    Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic> bm =
        Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic>::Zero(Dim * Dim, n);
    for (Index q = 0; q < nq; ++q)
      for (Index a = bq_offsets[q]; a < bq_offsets[q + 1]; ++a) {
        const Index i = bq_index[a];
        if (!band[i]) continue;
        const Vec<Dim> wn = boundary.weight[q] * spread[a] * boundary.normal[q];
        bs.col(i) += wn;
        const Mat m = wn * box.displacement(x.col(i), boundary.point[q]).transpose();
        bm.col(i) += Eigen::Map<const Eigen::Matrix<Real, Dim * Dim, 1>>(m.data());
      }
    zmax = mmax = 0;
    for (Index i = 0; i < n; ++i) {
      if (!band[i]) continue;
      Vec<Dim> S = bs.col(i);
      Mat M = Mat::Zero();
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        if (j == i) continue;
        S += area.col(k);
        M += area.col(k) * box.displacement(x.col(i), x.col(j)).transpose();
      }
      const Index r = row_of[i] * nc;
      b.segment<Dim>(r) = -S;
      zmax = std::max(zmax, S.norm() / std::pow(volume[i], d_exp));
      if (moment[i]) {
        const Mat E =
            2 * volume[i] * Mat::Identity() - M - 2 * Eigen::Map<const Mat>(bm.col(i).data());
        b.segment<Dim * Dim>(r + Dim) =
            scale[i] * Eigen::Map<const Eigen::Matrix<Real, Dim * Dim, 1>>(E.data());
        mmax = std::max(mmax, E.norm() / volume[i]);
      }
    }
  };
  Eigen::VectorXd b;
  defects(b, stats_.closure_before, stats_.defect_before);

  // C, column by column: pairs (j > i, both in the band), then the no-slip support entries.
  std::vector<Eigen::Triplet<Real>> t;
  std::vector<Index> pair_col(static_cast<std::size_t>(nl.pairs()), -1);
  Index ncol = 0;
  for (Index i = 0; i < n; ++i) {
    if (!band[i]) continue;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j <= i || !band[j]) continue;
      pair_col[k] = ncol;
      const Vec<Dim> r = box.displacement(x.col(i), x.col(j));
      for (int c = 0; c < Dim; ++c, ++ncol) {
        t.emplace_back(row_of[i] * nc + c, ncol, 1.0);
        t.emplace_back(row_of[j] * nc + c, ncol, -1.0);
        // delta_ij r_ij^T in row i and delta_ji r_ji^T = delta_ij r_ij^T in row j
        for (int e = 0; e < Dim; ++e) {
          if (moment[i]) t.emplace_back(row_of[i] * nc + Dim + c + Dim * e, ncol, scale[i] * r[e]);
          if (moment[j]) t.emplace_back(row_of[j] * nc + Dim + c + Dim * e, ncol, scale[j] * r[e]);
        }
      }
    }
  }
  std::vector<Index> entry_col(spread.size(), -1);
  for (Index q = 0; q < nq; ++q) {
    if (!no_slip(q)) continue;
    const Vec<Dim> nrm = boundary.normal[q];
    for (Index a = bq_offsets[q]; a < bq_offsets[q + 1]; ++a, ++ncol) {
      const Index i = bq_index[a];
      entry_col[a] = ncol;
      const Vec<Dim> dq = box.displacement(x.col(i), boundary.point[q]);
      for (int c = 0; c < Dim; ++c) {
        t.emplace_back(row_of[i] * nc + c, ncol, nrm[c]);
        if (moment[i])
          for (int e = 0; e < Dim; ++e)
            t.emplace_back(row_of[i] * nc + Dim + c + Dim * e, ncol, 2 * scale[i] * nrm[c] * dq[e]);
      }
      t.emplace_back(nr * nc + q_of[q], ncol, 1.0);
    }
  }
  const Index ncon = nr * nc + nwq;
  Eigen::SparseMatrix<Real> C(ncon, ncol);
  C.setFromTriplets(t.begin(), t.end());
  Eigen::SparseMatrix<Real> K = C * C.transpose();
  Real dmax = 0;
  for (Index r = 0; r < ncon; ++r) dmax = std::max(dmax, K.coeff(r, r));
  // The left null space of C (per connected part of the band: the discrete divergence theorem
  // for linear functions, with the fixed areas to the rest of the cloud; and the constraint rows
  // left empty) takes a shift eta; eta (C C^T + eta I)^-1, applied three times, is then the
  // projection onto that null space (it damps an eigenvalue sigma by (eta / (sigma + eta))^3).
  // That part of b, which no change can meet (a cloud that misses the theorem: jittered, or
  // graded with free far-field rows), is removed, and the rest is solved with refinement
  // against the unshifted C C^T.
  const Real eta = 1e-10 * dmax;
  Eigen::SparseMatrix<Real> Ks = K;
  for (Index r = 0; r < ncon; ++r) Ks.coeffRef(r, r) += eta;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Real>> ldlt(Ks);
  if (ldlt.info() != Eigen::Success)
    throw GeometryError(
        "scheme.viscous_area = consistent_walls_conservative: the factorisation of the wall "
        "band's system failed; use scheme.viscous_area = same");
  // The incompatible part is taken out of the first-moment targets only, so that closures and
  // sum_i beta_iq = 1 stay exact: the smallest D, zero off the moment rows, with N^T (b - D) = 0
  // for a basis N of the null space (eta (C C^T + eta I)^-1 cubed applied to random probes,
  // orthonormalised): D = P_m N (N^T P_m N)^+ N^T b. The null vectors without a moment part
  // (a constant closure multiplier per part of the band) are orthogonal to b already: every row
  // starts closed.
  auto project = [&](Eigen::VectorXd v) {
    for (int it = 0; it < 3; ++it) v = eta * ldlt.solve(v);
    return v;
  };
  auto moment_part = [&](Eigen::VectorXd v) {
    for (Index row = 0; row < nr; ++row) v.segment<Dim>(row * nc).setZero();
    v.tail(nwq).setZero();
    return v;
  };
  const Real bmax = std::max(b.lpNorm<Eigen::Infinity>(), Real(1e-300));
  Eigen::MatrixXd Nb;
  for (int probes = 4 * nc;; probes *= 2) {
    std::mt19937_64 gen(7);
    std::normal_distribution<Real> g01(0, 1);
    Eigen::MatrixXd Z(ncon, probes);
    for (int m = 0; m < probes; ++m) {
      Eigen::VectorXd z(ncon);
      for (Index r = 0; r < ncon; ++r) z[r] = g01(gen);
      Z.col(m) = project(z);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Z);
    qr.setThreshold(1e-8);
    const Index rank = qr.rank();
    Nb = qr.householderQ() * Eigen::MatrixXd::Identity(ncon, rank);
    if (rank < probes || probes >= ncon) break;
  }
  Eigen::MatrixXd PN(ncon, Nb.cols());
  for (Index m = 0; m < Nb.cols(); ++m) PN.col(m) = moment_part(Nb.col(m));
  const Eigen::MatrixXd G = Nb.transpose() * PN;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (G + G.transpose()));
  const Eigen::VectorXd nb = Nb.transpose() * b;
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(Nb.cols());
  const Real gmax = es.eigenvalues().size() ? es.eigenvalues().maxCoeff() : 0;
  for (Index m = 0; m < es.eigenvalues().size(); ++m)
    if (es.eigenvalues()[m] > 1e-10 * gmax)
      alpha += es.eigenvectors().col(m) * (es.eigenvectors().col(m).dot(nb) / es.eigenvalues()[m]);
  const Eigen::VectorXd shift = PN * alpha;
  b -= shift;
  stats_.incompatible = shift.lpNorm<Eigen::Infinity>() / bmax;
  Eigen::VectorXd lam = Eigen::VectorXd::Zero(ncon);
  for (int it = 0; it <= refinements; ++it) {
    const Eigen::VectorXd res = b - C * (C.transpose() * lam);
    lam += ldlt.solve(res);
    stats_.iterations = it + 1;
  }
  const Eigen::VectorXd dx = C.transpose() * lam;

  double change = 0, beta = 0;
  for (Index i = 0; i < n; ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      if (pair_col[k] < 0) continue;
      const Vec<Dim> d = dx.segment<Dim>(pair_col[k]);
      area.col(k) += d;
      area.col(nl.reverse(k)) -= d;
      change = std::max(change, d.norm());
    }
  for (Index q = 0; q < nq; ++q)
    for (Index a = bq_offsets[q]; a < bq_offsets[q + 1]; ++a)
      if (entry_col[a] >= 0) {
        const Real du = dx[entry_col[a]] / boundary.weight[q];
        spread[a] += du;
        beta = std::max(beta, std::abs(du));
      }
  defects(b, stats_.closure_after, stats_.defect_after);
  stats_.max_relative_change = amax > 0 ? change / amax : 0;
  stats_.compatibility = beta;
  stats_.closed_rows = nr;
  stats_.solves = 1;
}

template class WallSpreadCorrection<2>;
template class WallSpreadCorrection<3>;

}  // namespace mlsale
