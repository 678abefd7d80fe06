#pragma once
// Axis-aligned domain with per-direction periodicity. Periodic directions wrap positions and
// give minimum-image displacements; bounded directions are closed by walls (boundary module).
#include <array>
#include <cmath>

#include "core/types.hpp"

namespace mlsale {

template <int Dim>
struct Box {
  Vec<Dim> lo = Vec<Dim>::Zero();
  Vec<Dim> hi = Vec<Dim>::Ones();
  std::array<bool, Dim> periodic{};

  Vec<Dim> length() const { return hi - lo; }

  // Minimum-image displacement from a to b. Valid while interaction radii stay below half the
  // periodic length, which NeighborList checks.
  Vec<Dim> displacement(const Vec<Dim>& a, const Vec<Dim>& b) const {
    Vec<Dim> d = b - a;
    for (int k = 0; k < Dim; ++k) {
      if (!periodic[k]) continue;
      const Real L = hi[k] - lo[k];
      // Pairs inside the box need no image (the common case): std::round is a library call.
      if (std::abs(d[k]) > 0.5 * L) d[k] -= L * std::round(d[k] / L);
    }
    return d;
  }

  Vec<Dim> wrap(Vec<Dim> x) const {
    for (int k = 0; k < Dim; ++k) {
      if (!periodic[k]) continue;
      const Real L = hi[k] - lo[k];
      x[k] = lo[k] + (x[k] - lo[k]) - L * std::floor((x[k] - lo[k]) / L);
      if (x[k] >= hi[k]) x[k] = lo[k];
    }
    return x;
  }

  bool contains(const Vec<Dim>& x) const {
    for (int k = 0; k < Dim; ++k)
      if (x[k] < lo[k] || x[k] > hi[k]) return false;
    return true;
  }
};

}  // namespace mlsale
