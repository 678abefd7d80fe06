#pragma once
// Point-cloud generators: lattices and seeded jittered lattices in periodic or bounded boxes.
#include <array>
#include <cstdint>

#include "particles/particle_set.hpp"

namespace mlsale {

template <int Dim>
struct LatticeSpec {
  Box<Dim> box;
  std::array<Index, Dim> n{};  // particles per direction
  Real h_over_dx = 1.3;        // smoothing length in units of the lattice spacing
  Real jitter = 0.0;           // random displacement, fraction of the spacing, in [0, 0.5)
  std::uint64_t seed = 1;
};

// Cell-centred lattice: particle k sits at lo + (k + 1/2) dx, so a bounded box keeps half a
// spacing between the outermost particles and the wall, and each particle's volume is exactly
// prod(dx). Jitter moves each coordinate by U(-jitter, jitter) * dx; in bounded directions the
// particle is reflected back inside so no particle leaves the domain.
template <int Dim>
ParticleSet<Dim> make_lattice(const LatticeSpec<Dim>& spec);

// Lattice with n particles along the shortest side and square cells (spacing L_min / n).
template <int Dim>
LatticeSpec<Dim> lattice_with_resolution(const Box<Dim>& box, Index resolution, Real h_over_dx,
                                         Real jitter, std::uint64_t seed);

}  // namespace mlsale
