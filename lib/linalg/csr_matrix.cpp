#include "linalg/csr_matrix.hpp"

#include <cmath>

namespace mlsale {

Real power_iteration_radius(const CsrMatrix& J, int iterations) {
  std::vector<Real> v(static_cast<std::size_t>(J.rows)), w(v.size());
  for (std::size_t a = 0; a < v.size(); ++a) v[a] = 1.0 + 0.37 * std::sin(1.7 * a);  // generic
  Real lambda = 0;
  for (int it = 0; it < iterations; ++it) {
    Real norm = 0;
    for (Index r = 0; r < J.rows; ++r) {
      Real s = 0;
      for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k) s += J.val[k] * v[J.col[k]];
      w[r] = s;
      norm += s * s;
    }
    norm = std::sqrt(norm);
    Real vn = 0;
    for (Real x : v) vn += x * x;
    lambda = norm / std::sqrt(vn);
    if (!(norm > 0)) break;
    for (std::size_t a = 0; a < v.size(); ++a) v[a] = w[a] / norm;
  }
  return lambda;
}

}  // namespace mlsale
