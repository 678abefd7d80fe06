#pragma once
// Byte-for-byte comparison of two right-hand sides, for the tests of the batched kernels that
// must reproduce the per-pair paths' bits (test_advective_batch, test_diffusive_batch).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/types.hpp"

namespace mlsale::testing {

// Entries of a and b whose bytes differ. Built with FMA (e.g. -march=native) the two paths are
// contracted differently: there, entries farther apart than 1e-12 of max |a| (round-off only).
inline Index differing_entries(const std::vector<Real>& a, const std::vector<Real>& b) {
  REQUIRE(a.size() == b.size());
  Real scale = 0;
  for (Real v : a) scale = std::max(scale, std::abs(v));
  CHECK(scale > 0);  // the comparison is not between two zero vectors
  Index differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
#if defined(__FMA__)
    if (!(std::abs(a[k] - b[k]) <= 1e-12 * scale)) ++differ;
#else
    if (std::memcmp(&a[k], &b[k], sizeof(Real)) != 0) ++differ;
#endif
  return differ;
}

}  // namespace mlsale::testing
