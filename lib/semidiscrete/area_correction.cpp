#include "semidiscrete/area_correction.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"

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
      if (j == i || !live_[k]) continue;
      Mat L = L_i;
      if (on_[j]) L += Eigen::Map<const Mat>(lam.col(j).data());
      const Vec<Dim> r = r_.col(k);
      c += 0.5 * (L * r) * r.transpose();  // delta_ij r_ij^T
    }
    out.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(c.data());
  }
}

template <int Dim>
void AreaCorrection<Dim>::apply(
    const NeighborList<Dim>& nl, const Box<Dim>& box,
    const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x, const Eigen::VectorXd& volume,
    const std::vector<char>& constrained,
    const Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic>& boundary_moment,
    Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area) {
  nl_ = &nl;
  on_ = constrained;
  const Index n = nl.size();
  r_.resize(Dim, nl.pairs());
  live_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  Multipliers b(nm, n);
  // Block-Jacobi preconditioner: the row's own block, (1/2) sum_j r r^T acting on each row of
  // L_i, so one Dim x Dim inverse per row.
  Eigen::Matrix<Real, nm, Eigen::Dynamic> rr_inv(nm, n);
  double defect = 0;
  Real amax = 0;
#pragma omp parallel for schedule(static) reduction(max : defect, amax)
  for (Index i = 0; i < n; ++i) {
    Mat M = Mat::Zero(), R = Mat::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      const Real an = area.col(k).norm();
      amax = std::max(amax, an);
      if (j == i || !(an > 0)) continue;
      live_[k] = 1;
      r_.col(k) = box.displacement(x.col(i), x.col(j));
      M += area.col(k) * r_.col(k).transpose();
      R += 0.5 * r_.col(k) * r_.col(k).transpose();
    }
    Mat E = 2 * volume[i] * Mat::Identity() - M;
    if (boundary_moment.cols() == n) E -= 2 * Eigen::Map<const Mat>(boundary_moment.col(i).data());
    Mat Ri = Mat::Identity();
    if (on_[i]) {
      defect = std::max(defect, E.norm() / volume[i]);
      Ri = R.ldlt().solve(Mat::Identity());
    }
    b.col(i) =
        on_[i] ? Eigen::Matrix<Real, nm, 1>(Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(E.data()))
               : Eigen::Matrix<Real, nm, 1>::Zero();
    rr_inv.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(Ri.data());
  }
  ++stats_.solves;
  stats_.defect_before = defect;
  stats_.iterations = 0;

  // Preconditioned conjugate gradients on the constrained rows, from the last multipliers.
  // From zero, not from the last solve: the areas stay a function of the positions and volumes
  // alone, so a restarted run repeats the bits of an uninterrupted one (cli_restart).
  lam_.setZero(nm, n);
  auto precondition = [&](const Multipliers& r, Multipliers& z) {
    z.resize(nm, n);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      const Mat Ri = Eigen::Map<const Mat>(rr_inv.col(i).data());
      const Mat Ci = Eigen::Map<const Mat>(r.col(i).data());
      const Mat Zi = Ci * Ri;  // the block maps L_i to L_i R
      z.col(i) = Eigen::Map<const Eigen::Matrix<Real, nm, 1>>(Zi.data());
    }
  };
  const double bnorm = b.norm();
  const double bscale = 2 * volume.maxCoeff() * std::sqrt(static_cast<double>(n));
  Multipliers Ap, res, zv, p;
  const bool solve = bnorm > 1e-13 * bscale;  // lattices: the defect is round-off
  if (solve) {
    apply_operator(lam_, Ap);
    res = b - Ap;
    precondition(res, zv);
    p = zv;
    double rz = (res.cwiseProduct(zv)).sum();
    while (res.norm() > tolerance * bnorm) {
      if (stats_.iterations >= max_iterations || !(rz > 0)) {
        std::ostringstream msg;
        msg << "scheme.area = consistent or consistent_walls: the area-correction system did "
               "not converge ("
            << stats_.iterations << " CG iterations, residual " << res.norm() / bnorm
            << " of the right-hand side; largest first-moment defect " << defect
            << "); the cloud is too irregular for this correction, use scheme.area = "
               "antisymmetric";
        throw GeometryError(msg.str());
      }
      apply_operator(p, Ap);
      const double alpha = rz / (p.cwiseProduct(Ap)).sum();
      lam_ += alpha * p;
      res -= alpha * Ap;
      precondition(res, zv);
      const double rz_new = (res.cwiseProduct(zv)).sum();
      p = zv + (rz_new / rz) * p;
      rz = rz_new;
      ++stats_.iterations;
    }
  }

  // delta_ij from the multipliers: the same bits, negated, in row j (r_ji = -r_ij exactly).
  double change = 0, after = 0;
  long rev0 = 0, rev1 = 0;
#pragma omp parallel for schedule(static) reduction(max : change, after) reduction(+ : rev0, rev1)
  for (Index i = 0; i < n; ++i) {
    Mat M = Mat::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || !live_[k]) continue;
      if (area.col(k).dot(r_.col(k)) < 0) ++rev0;
      if (solve && (on_[i] || on_[j])) {
        Mat L = on_[i] ? Mat(Eigen::Map<const Mat>(lam_.col(i).data())) : Mat(Mat::Zero());
        if (on_[j]) L += Eigen::Map<const Mat>(lam_.col(j).data());
        const Vec<Dim> d = 0.5 * (L * r_.col(k));
        area.col(k) += d;
        change = std::max(change, d.norm());
      }
      if (area.col(k).dot(r_.col(k)) < 0) ++rev1;
      M += area.col(k) * r_.col(k).transpose();
    }
    if (on_[i]) {
      Mat E = 2 * volume[i] * Mat::Identity() - M;
      if (boundary_moment.cols() == n)
        E -= 2 * Eigen::Map<const Mat>(boundary_moment.col(i).data());
      after = std::max(after, E.norm() / volume[i]);
    }
  }
  stats_.defect_after = after;
  stats_.reversed_before = rev0;
  stats_.reversed_after = rev1;
  stats_.max_relative_change = amax > 0 ? change / amax : 0;
}

template class AreaCorrection<2>;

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

template <int Dim>
void AreaClosure<Dim>::apply(const NeighborList<Dim>& nl, const Eigen::VectorXd& volume,
                             const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum,
                             Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area) {
  nl_ = &nl;
  const Index n = nl.size();
  live_.assign(static_cast<std::size_t>(nl.pairs()), 0);
  Field b(Dim, n);
  Eigen::VectorXd degree(n);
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
      // A live pair is one with a nonzero area in both rows (the areas are antisymmetric).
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
  // The Laplacian cannot reach the constants of each connected component of the pair graph. On
  // one component the defects sum to zero up to round-off. A cloud torn apart (a Lagrangian or
  // ALE rarefaction: the ALE Sod tube) has several; a part that lacks the face across its tear
  // keeps its net defect, spread evenly over its rows. Without this projection CG diverged.
  std::vector<Index> comp(static_cast<std::size_t>(n), -1);
  std::vector<Index> stack;
  Index ncomp = 0;
  for (Index s = 0; s < n; ++s) {
    if (comp[s] >= 0) continue;
    comp[s] = ncomp;
    stack.assign(1, s);
    while (!stack.empty()) {
      const Index i = stack.back();
      stack.pop_back();
      for (Index k = nl.begin(i); k < nl.end(i); ++k)
        if (live_[k] && comp[nl.neighbor(k)] < 0) {
          comp[nl.neighbor(k)] = ncomp;
          stack.push_back(nl.neighbor(k));
        }
    }
    ++ncomp;
  }
  Field mean = Field::Zero(Dim, ncomp);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(ncomp);
  for (Index i = 0; i < n; ++i) {
    mean.col(comp[i]) += b.col(i);
    count[comp[i]] += 1;
  }
  for (Index i = 0; i < n; ++i) b.col(i) -= mean.col(comp[i]) / count[comp[i]];
  stats_.components = ncomp;
  ++stats_.solves;
  stats_.defect_before = defect;
  stats_.iterations = 0;

  lam_.setZero(Dim, n);  // from zero, as AreaCorrection: restarts repeat the bits
  const double bnorm = b.norm();
  const double bscale = amax * std::sqrt(static_cast<double>(n));
  const bool solve = bnorm > 1e-13 * bscale;  // lattices: the defect is round-off
  if (solve) {
    Field Ap, res, z, p;
    laplacian(lam_, Ap);
    res = b - Ap;
    z = res.array().rowwise() / degree.transpose().array();
    p = z;
    double rz = res.cwiseProduct(z).sum();
    while (res.norm() > tolerance * bnorm) {
      if (stats_.iterations >= max_iterations || !(rz > 0)) {
        std::ostringstream msg;
        msg << "scheme.area = closed: the area-closure system did not converge ("
            << stats_.iterations << " CG iterations, residual " << res.norm() / bnorm
            << " of the right-hand side; largest zeroth-moment defect " << defect
            << "); the neighbour graph may be disconnected, use scheme.area = antisymmetric";
        throw GeometryError(msg.str());
      }
      laplacian(p, Ap);
      const double alpha = rz / p.cwiseProduct(Ap).sum();
      lam_ += alpha * p;
      res -= alpha * Ap;
      z = res.array().rowwise() / degree.transpose().array();
      const double rz_new = res.cwiseProduct(z).sum();
      p = z + (rz_new / rz) * p;
      rz = rz_new;
      ++stats_.iterations;
    }
  }

  // delta_ij = l_i - l_j: the same bits, negated, in row j.
  double change = 0, after = 0;
#pragma omp parallel for schedule(static) reduction(max : change, after)
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> S = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      if (!live_[k]) continue;
      if (solve) {
        const Vec<Dim> d = lam_.col(i) - lam_.col(nl.neighbor(k));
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

template class AreaClosure<2>;

}  // namespace mlsale
