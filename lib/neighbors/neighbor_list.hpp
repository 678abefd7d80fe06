#pragma once
// Cell-list neighbour search and CSR neighbour lists with periodic images (minimum image) and a
// Verlet skin. The list is symmetric: j is a neighbour of i iff i is one of j, with the pair
// radius kappa * max(h_i, h_j) + skin, which is what the antisymmetric areas A_ij need. Each row
// is sorted and contains i itself, so rows are also the sparsity pattern of one-ring operators.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "particles/box.hpp"

namespace mlsale {

template <int Dim>
class CellList {
 public:
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  CellList() = default;
  CellList(const Box<Dim>& box, const Positions& x, Real cell_size);

  // Calls f(j) for every particle j in the cells overlapping the ball of radius <= cell_size
  // around p, each at most once. The caller tests the actual distance.
  template <class F>
  void for_each_candidate(const Vec<Dim>& p, F&& f) const;

  Index cells() const { return static_cast<Index>(cell_start_.size()) - 1; }

 private:
  std::array<Index, Dim> cell_of(const Vec<Dim>& p) const;

  Box<Dim> box_;
  Vec<Dim> origin_;
  Real cell_size_ = 0;
  std::array<Index, Dim> ncell_{};
  std::vector<Index> cell_start_;  // CSR over cells
  std::vector<Index> cell_items_;
};

template <int Dim>
class NeighborList {
 public:
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  // kappa: kernel support radius in units of h (W(r, h) = 0 for r >= kappa h).
  void build(const Box<Dim>& box, const Positions& x, const Eigen::VectorXd& h, Real kappa,
             Real skin);

  // True when a pair that now interacts, |x_i - x_j| < kappa max(h_i, h_j), may be missing from
  // the list: when twice the largest displacement since the last build plus kappa times the
  // largest growth of h exceeds the skin (with h unchanged: a particle moved more than half the
  // skin). Then |r_ij(build)| < kappa max(h_i, h_j)(build) + skin still holds for such a pair.
  bool needs_rebuild(const Positions& x) const;
  bool needs_rebuild(const Positions& x, const Eigen::VectorXd& h) const;

  Index size() const { return static_cast<Index>(offsets_.size()) - 1; }
  Index pairs() const { return offsets_.empty() ? 0 : offsets_.back(); }
  Index begin(Index i) const { return offsets_[i]; }
  Index end(Index i) const { return offsets_[i + 1]; }
  Index neighbor(Index k) const { return nbr_[k]; }
  // Position in row j of the entry for i, for the pair stored at k = (i, j).
  Index reverse(Index k) const { return offsets_[nbr_[k]] + reverse_[k]; }
  const std::vector<Index>& offsets() const { return offsets_; }
  const std::vector<Index>& indices() const { return nbr_; }
  const Box<Dim>& box() const { return box_; }
  Real kappa() const { return kappa_; }
  Real skin() const { return skin_; }
  long builds() const { return builds_; }
  const CellList<Dim>& cells() const { return cells_; }

 private:
  Box<Dim> box_;
  Real kappa_ = 2;
  Real skin_ = 0;
  Positions x_ref_;
  Eigen::VectorXd h_ref_;
  std::vector<Index> offsets_;
  std::vector<Index> nbr_;
  // reverse(k) - begin(j): the offset within row j (32 bits: half the memory of a global
  // position, which needs 64 bits beyond 2^31 list entries)
  std::vector<std::int32_t> reverse_;
  CellList<Dim> cells_;
  long builds_ = 0;
};

// ---- template implementation of the hot query ----------------------------------------------
template <int Dim>
template <class F>
void CellList<Dim>::for_each_candidate(const Vec<Dim>& p, F&& f) const {
  const auto c = cell_of(p);
  std::array<std::array<Index, 3>, Dim> span{};
  std::array<int, Dim> count{};
  for (int k = 0; k < Dim; ++k) {
    // Fewer than three cells in a direction: visit each cell once instead of wrapping twice.
    if (ncell_[k] < 3) {
      count[k] = static_cast<int>(ncell_[k]);
      for (int a = 0; a < count[k]; ++a) span[k][a] = a;
      continue;
    }
    int n = 0;
    for (int o = -1; o <= 1; ++o) {
      Index q = c[k] + o;
      if (box_.periodic[k]) {
        q = (q + ncell_[k]) % ncell_[k];
      } else if (q < 0 || q >= ncell_[k]) {
        continue;
      }
      span[k][n++] = q;
    }
    count[k] = n;
  }
  std::array<int, Dim> it{};
  while (true) {
    Index flat = 0;
    for (int k = Dim - 1; k >= 0; --k) flat = flat * ncell_[k] + span[k][it[k]];
    for (Index a = cell_start_[flat]; a < cell_start_[flat + 1]; ++a) f(cell_items_[a]);
    int k = 0;
    while (k < Dim && ++it[k] == count[k]) it[k++] = 0;
    if (k == Dim) break;
  }
}

}  // namespace mlsale
