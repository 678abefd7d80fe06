#pragma once
// The smooth test function of the MLS convergence study (drivers/mls_convergence.cpp) and its
// exact gradient, on the unit square:
//   bounded:  f(x, y) = sin(2.1 x + 0.3) cos(1.7 y − 0.2) + 0.3 x y²  (not periodic: the MLS
//             supports are truncated at the walls),
//   periodic: f(x, y) = sin(2π x + 0.3) cos(2π y − 0.2).
// 2D, as the study is.
#include "core/types.hpp"

namespace mlsale {

struct MlsTestFunction {
  bool periodic = false;
  Real value(const Vec<2>& x) const;
  Vec<2> gradient(const Vec<2>& x) const;
};

}  // namespace mlsale
