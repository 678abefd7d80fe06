#pragma once
// Small point clouds shared by the unit tests.
#include "neighbors/neighbor_list.hpp"
#include "particles/generators.hpp"

namespace mlsale::testing {

template <int Dim>
ParticleSet<Dim> unit_cloud(Index n, Real jitter, bool periodic, Real h_over_dx = 1.6,
                            std::uint64_t seed = 7) {
  LatticeSpec<Dim> s;
  for (int k = 0; k < Dim; ++k) {
    s.box.lo[k] = 0;
    s.box.hi[k] = 1;
    s.box.periodic[k] = periodic;
    s.n[k] = n;
  }
  s.h_over_dx = h_over_dx;
  s.jitter = jitter;
  s.seed = seed;
  return make_lattice(s);
}

template <int Dim>
Box<Dim> unit_box(bool periodic) {
  Box<Dim> b;
  for (int k = 0; k < Dim; ++k) b.periodic[k] = periodic;
  return b;
}

}  // namespace mlsale::testing
