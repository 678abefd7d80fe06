#pragma once
// Small point clouds shared by the unit tests.
#include "neighbors/neighbor_list.hpp"
#include "particles/boundary.hpp"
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

// A channel strip 6 particles wide, periodic in x, n across the unit height y in [0, 1], between
// no-slip walls at y = 0 and 1 (the Couette/Poiseuille geometry).
struct ChannelStrip {
  LatticeSpec<2> spec;
  ParticleSet<2> particles;
  Boundary<2> walls;
};
inline ChannelStrip channel_strip(Index n) {
  ChannelStrip c;
  c.spec.box.hi = {6.0 / n, 1.0};
  c.spec.box.periodic = {true, false};
  c.spec.n = {6, n};
  c.spec.h_over_dx = 1.3;
  c.particles = make_lattice(c.spec);
  std::array<BoundaryCondition<2>, 4> sides{};
  for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
  c.walls = make_box_boundary(c.spec.box, 1.0 / n, c.particles.h[0], sides);
  return c;
}

}  // namespace mlsale::testing
