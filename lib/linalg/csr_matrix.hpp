#pragma once
// Compressed sparse row matrices and the one builder every pattern in the code comes from (the
// Jacobian's two-ring pattern, its scalar graph for the LU estimate, the diffusion
// preconditioner's one-ring pattern).
#include <algorithm>
#include <vector>

#include "core/types.hpp"

namespace mlsale {

// Compressed sparse row matrix. The pattern (row_ptr, col) stays fixed between neighbour
// rebuilds; values are rewritten on every Jacobian evaluation, including explicit zeros, so
// the factorisation's symbolic analysis can be reused.
struct CsrMatrix {
  Index rows = 0;
  Index cols = 0;
  std::vector<Index> row_ptr;  // size rows + 1
  std::vector<Index> col;      // sorted within each row, diagonal always present
  std::vector<Real> val;       // size row_ptr.back()
  Index nnz() const { return row_ptr.empty() ? 0 : row_ptr.back(); }
  // Position of entry (r, c) in col/val, or -1 when the pattern has none (binary search).
  Index find(Index r, Index c) const {
    const auto b = col.begin() + row_ptr[r], e = col.begin() + row_ptr[r + 1];
    const auto it = std::lower_bound(b, e, c);
    return it != e && *it == c ? static_cast<Index>(it - col.begin()) : -1;
  }
};

// The CSR builder: a rows x cols pattern whose row r holds the columns that
// row_columns(r, out) appends to out (in any order, repeats allowed: each row is sorted and
// made unique here). Values are explicit zeros.
template <class RowColumns>
CsrMatrix csr_pattern(Index rows, Index cols, RowColumns&& row_columns) {
  CsrMatrix A;
  A.rows = rows;
  A.cols = cols;
  A.row_ptr.assign(static_cast<std::size_t>(rows + 1), 0);
  std::vector<Index> c;
  for (Index r = 0; r < rows; ++r) {
    c.clear();
    row_columns(r, c);
    // Rows of block patterns arrive sorted: the check is linear, the sort would not be.
    if (!std::is_sorted(c.begin(), c.end())) std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    A.col.insert(A.col.end(), c.begin(), c.end());
    A.row_ptr[r + 1] = static_cast<Index>(A.col.size());
  }
  A.val.assign(A.col.size(), 0.0);
  return A;
}

// The same from one column list per row (cols_per_row.size() rows).
inline CsrMatrix csr_pattern(const std::vector<std::vector<Index>>& cols_per_row, Index cols) {
  return csr_pattern(static_cast<Index>(cols_per_row.size()), cols,
                     [&](Index r, std::vector<Index>& out) {
                       const auto& l = cols_per_row[static_cast<std::size_t>(r)];
                       out.insert(out.end(), l.begin(), l.end());
                     });
}

// Largest |eigenvalue| of A by power iteration from a fixed generic start vector (for
// measurements and tests: the spectral radius of d f_I / d y).
Real power_iteration_radius(const CsrMatrix& A, int iterations);

}  // namespace mlsale
