#pragma once
// Convergence tables in the style of deal.II's tutorials: one row per resolution, error columns,
// and the observed order log(e_{k-1}/e_k) / log(h_{k-1}/h_k) between consecutive rows.
#include <ostream>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace mlsale {

class ConvergenceTable {
 public:
  // Columns that carry an observed order; `key` columns (e.g. "degree") group rows, and orders
  // are only computed between consecutive rows with equal keys.
  ConvergenceTable(std::vector<std::string> key_columns, std::vector<std::string> error_columns);

  void add_row(const std::vector<std::string>& keys, Real h, Index particles,
               const std::vector<Real>& errors);

  // Observed order of column c at row r (NaN for the first row of a group).
  Real order(std::size_t row, std::size_t column) const;
  // Order between the last two rows of the group with these keys.
  Real final_order(const std::vector<std::string>& keys, std::size_t column) const;

  void print(std::ostream& os) const;
  void write_csv(const std::string& path) const;

  std::size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& error_columns() const { return error_cols_; }

 private:
  struct Row {
    std::vector<std::string> keys;
    Real h;
    Index particles;
    std::vector<Real> errors;
  };
  std::vector<std::string> key_cols_, error_cols_;
  std::vector<Row> rows_;
};

}  // namespace mlsale
