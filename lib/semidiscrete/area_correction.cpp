#include "semidiscrete/area_correction.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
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

}  // namespace mlsale
