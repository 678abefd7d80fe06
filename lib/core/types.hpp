#pragma once
// Scalar and index types, and fixed-size small vectors used across the library.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace mlsale {

using Real = double;
using Index = std::ptrdiff_t;  // matches Eigen::Index; pair counts exceed 2^31 at 10^8 pairs

template <int Dim>
using Vec = Eigen::Matrix<Real, Dim, 1>;

template <int Dim>
using Mat = Eigen::Matrix<Real, Dim, Dim>;

}  // namespace mlsale
