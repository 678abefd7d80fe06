#include "analysis/convergence_table.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "core/errors.hpp"

namespace mlsale {

ConvergenceTable::ConvergenceTable(std::vector<std::string> key_columns,
                                   std::vector<std::string> error_columns)
    : key_cols_(std::move(key_columns)), error_cols_(std::move(error_columns)) {}

void ConvergenceTable::add_row(const std::vector<std::string>& keys, Real h, Index particles,
                               const std::vector<Real>& errors) {
  if (keys.size() != key_cols_.size() || errors.size() != error_cols_.size())
    throw Error("ConvergenceTable::add_row: wrong number of columns");
  rows_.push_back({keys, h, particles, errors});
}

Real ConvergenceTable::order(std::size_t r, std::size_t c) const {
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  if (r == 0 || r >= rows_.size() || rows_[r].keys != rows_[r - 1].keys) return nan;
  const Row &a = rows_[r - 1], &b = rows_[r];
  return std::log(a.errors[c] / b.errors[c]) / std::log(a.h / b.h);
}

Real ConvergenceTable::final_order(const std::vector<std::string>& keys, std::size_t c) const {
  for (std::size_t r = rows_.size(); r-- > 1;)
    if (rows_[r].keys == keys) return order(r, c);
  return std::numeric_limits<Real>::quiet_NaN();
}

void ConvergenceTable::print(std::ostream& os) const {
  char buf[64];
  std::string head;
  for (const auto& k : key_cols_) {
    std::snprintf(buf, sizeof buf, "%-10s", k.c_str());
    head += buf;
  }
  std::snprintf(buf, sizeof buf, "%10s %11s", "particles", "h");
  head += buf;
  for (const auto& e : error_cols_) {
    std::snprintf(buf, sizeof buf, " %14s %6s", e.c_str(), "order");
    head += buf;
  }
  os << head << "\n" << std::string(head.size(), '-') << "\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    std::string line;
    for (const auto& k : rows_[r].keys) {
      std::snprintf(buf, sizeof buf, "%-10s", k.c_str());
      line += buf;
    }
    std::snprintf(buf, sizeof buf, "%10ld %11.4e", static_cast<long>(rows_[r].particles),
                  rows_[r].h);
    line += buf;
    for (std::size_t c = 0; c < error_cols_.size(); ++c) {
      const Real o = order(r, c);
      if (std::isnan(o))
        std::snprintf(buf, sizeof buf, " %14.4e %6s", rows_[r].errors[c], "-");
      else
        std::snprintf(buf, sizeof buf, " %14.4e %6.2f", rows_[r].errors[c], o);
      line += buf;
    }
    os << line << "\n";
  }
}

void ConvergenceTable::write_csv(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw IoError("cannot write convergence table to '" + path + "'");
  for (const auto& k : key_cols_) f << k << ",";
  f << "particles,h";
  for (const auto& e : error_cols_) f << "," << e << "," << e << "_order";
  f << "\n";
  f.precision(17);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (const auto& k : rows_[r].keys) f << k << ",";
    f << rows_[r].particles << "," << rows_[r].h;
    for (std::size_t c = 0; c < error_cols_.size(); ++c) {
      const Real o = order(r, c);
      f << "," << rows_[r].errors[c] << ",";
      if (!std::isnan(o)) f << o;
    }
    f << "\n";
  }
  if (!f) throw IoError("error while writing '" + path + "'");
}

}  // namespace mlsale
