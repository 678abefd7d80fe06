#include "neighbors/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

template <int Dim>
CellList<Dim>::CellList(const Box<Dim>& box, const Positions& x, Real cell_size)
    : box_(box), cell_size_(cell_size) {
  const Index n = x.cols();
  Vec<Dim> lo = box.lo, hi = box.hi;
  // Bounded directions: particles may sit anywhere (moving clouds), so size cells on the data.
  for (int k = 0; k < Dim; ++k) {
    if (box.periodic[k] || n == 0) continue;
    lo[k] = std::min(lo[k], x.row(k).minCoeff());
    hi[k] = std::max(hi[k], x.row(k).maxCoeff());
  }
  origin_ = lo;
  Index total = 1;
  for (int k = 0; k < Dim; ++k) {
    const Real L = hi[k] - lo[k];
    ncell_[k] = std::max<Index>(1, static_cast<Index>(std::floor(L / cell_size)));
    // Periodic cells must tile the period exactly, so they are at least cell_size wide.
    if (!box.periodic[k])
      ncell_[k] = std::max<Index>(1, static_cast<Index>(std::ceil(L / cell_size)));
    total *= ncell_[k];
  }
  cell_start_.assign(static_cast<std::size_t>(total + 1), 0);
  std::vector<Index> cell_index(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    const auto c = cell_of(x.col(i));
    Index flat = 0;
    for (int k = Dim - 1; k >= 0; --k) flat = flat * ncell_[k] + c[k];
    cell_index[i] = flat;
    ++cell_start_[flat + 1];
  }
  for (Index c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<std::size_t>(n));
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Index i = 0; i < n; ++i) cell_items_[fill[cell_index[i]]++] = i;
}

template <int Dim>
std::array<Index, Dim> CellList<Dim>::cell_of(const Vec<Dim>& p) const {
  std::array<Index, Dim> c{};
  for (int k = 0; k < Dim; ++k) {
    Real s = p[k];
    if (box_.periodic[k]) {
      const Real L = box_.hi[k] - box_.lo[k];
      s = box_.lo[k] + (s - box_.lo[k]) - L * std::floor((s - box_.lo[k]) / L);
      const Real w = L / static_cast<Real>(ncell_[k]);
      c[k] = static_cast<Index>(std::floor((s - box_.lo[k]) / w));
    } else {
      c[k] = static_cast<Index>(std::floor((s - origin_[k]) / cell_size_));
    }
    c[k] = std::clamp<Index>(c[k], 0, ncell_[k] - 1);
  }
  return c;
}

template <int Dim>
void NeighborList<Dim>::build(const Box<Dim>& box, const Positions& x, const Eigen::VectorXd& h,
                              Real kappa, Real skin) {
  const Index n = x.cols();
  box_ = box;
  kappa_ = kappa;
  skin_ = skin;
  const Real hmax = n > 0 ? h.maxCoeff() : 0.0;
  const Real cell = kappa * hmax + skin;
  for (int k = 0; k < Dim; ++k) {
    if (box.periodic[k] && 2 * cell >= box.hi[k] - box.lo[k]) {
      std::ostringstream m;
      m << "interaction radius " << cell << " is not below half the periodic length "
        << box.hi[k] - box.lo[k] << " in direction " << k
        << "; use more particles or a smaller smoothing length";
      throw GeometryError(m.str());
    }
  }
  cells_ = CellList<Dim>(box, x, cell);
  std::vector<std::vector<Index>> rows(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    const Vec<Dim> xi = x.col(i);
    auto& row = rows[i];
    cells_.for_each_candidate(xi, [&](Index j) {
      const Real r = kappa * std::max(h[i], h[j]) + skin;
      if (box.displacement(xi, x.col(j)).squaredNorm() < r * r) row.push_back(j);
    });
    std::sort(row.begin(), row.end());
  }
  offsets_.assign(static_cast<std::size_t>(n + 1), 0);
  for (Index i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + static_cast<Index>(rows[i].size());
  nbr_.resize(static_cast<std::size_t>(offsets_.back()));
  reverse_.resize(nbr_.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    std::copy(rows[i].begin(), rows[i].end(), nbr_.begin() + offsets_[i]);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    for (Index k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const Index j = nbr_[k];
      const auto first = nbr_.begin() + offsets_[j];
      const auto last = nbr_.begin() + offsets_[j + 1];
      reverse_[k] = static_cast<std::int32_t>(std::lower_bound(first, last, i) - first);
    }
  }
  x_ref_ = x;
  h_ref_ = h;
  ++builds_;
}

template <int Dim>
bool NeighborList<Dim>::needs_rebuild(const Positions& x) const {
  if (x.cols() != x_ref_.cols()) return true;
  const Real limit2 = 0.25 * skin_ * skin_;
  for (Index i = 0; i < x.cols(); ++i)
    if (box_.displacement(x_ref_.col(i), x.col(i)).squaredNorm() > limit2) return true;
  return false;
}

template <int Dim>
bool NeighborList<Dim>::needs_rebuild(const Positions& x, const Eigen::VectorXd& h) const {
  if (needs_rebuild(x)) return true;
  if (h.size() != h_ref_.size()) return true;
  Real grow = 0;
  for (Index i = 0; i < h.size(); ++i) grow = std::max(grow, h[i] - h_ref_[i]);
  if (!(grow > 0)) return false;  // h did not grow: the position test alone is exact
  Real move2 = 0;
  for (Index i = 0; i < x.cols(); ++i)
    move2 = std::max(move2, box_.displacement(x_ref_.col(i), x.col(i)).squaredNorm());
  return 2 * std::sqrt(move2) + kappa_ * grow > skin_;
}

template class CellList<1>;
template class CellList<2>;
template class CellList<3>;
template class NeighborList<1>;
template class NeighborList<2>;
template class NeighborList<3>;

}  // namespace mlsale
