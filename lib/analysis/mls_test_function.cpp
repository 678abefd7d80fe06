#include "analysis/mls_test_function.hpp"

#include <cmath>

namespace mlsale {

Real MlsTestFunction::value(const Vec<2>& x) const {
  if (periodic) return std::sin(2 * M_PI * x[0] + 0.3) * std::cos(2 * M_PI * x[1] - 0.2);
  return std::sin(2.1 * x[0] + 0.3) * std::cos(1.7 * x[1] - 0.2) + 0.3 * x[0] * x[1] * x[1];
}

Vec<2> MlsTestFunction::gradient(const Vec<2>& x) const {
  if (periodic) {
    const Real k = 2 * M_PI;
    return Vec<2>(k * std::cos(k * x[0] + 0.3) * std::cos(k * x[1] - 0.2),
                  -k * std::sin(k * x[0] + 0.3) * std::sin(k * x[1] - 0.2));
  }
  return Vec<2>(2.1 * std::cos(2.1 * x[0] + 0.3) * std::cos(1.7 * x[1] - 0.2) + 0.3 * x[1] * x[1],
                -1.7 * std::sin(2.1 * x[0] + 0.3) * std::sin(1.7 * x[1] - 0.2) + 0.6 * x[0] * x[1]);
}

}  // namespace mlsale
