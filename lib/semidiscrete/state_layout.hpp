#pragma once
// The ODE state of SemiDiscreteOperator, particle-major blocks:
//   [ V_i U_i ]  nvar * N   always (mass, momentum, total energy carried by particle i)
//   [ x_i ]      Dim * N    only when particles move (transport != eulerian), unwrapped
//   [ V_i ]      N          only when particles move
// With w = 0 positions and volumes leave the state and the geometry is built once. Every index
// into such a state (the operator's terms, the preconditioner, the Jacobian, checkpoints) comes
// from here.
#include "core/types.hpp"

namespace mlsale {

template <int Dim>
struct StateLayout {
  static constexpr int nvar = Dim + 2;

  Index n = 0;          // particles
  bool moving = false;  // positions and volumes are part of the state

  StateLayout() = default;
  StateLayout(Index particles, bool moves) : n(particles), moving(moves) {}

  Index size() const { return n * nvar + (moving ? n * (Dim + 1) : 0); }
  // The V U block: the unknowns of the implicit (diffusive) part.
  Index conserved_size() const { return n * nvar; }
  Index conserved(Index i, int v = 0) const { return i * nvar + v; }
  // Positions block (moving clouds).
  Index positions_begin() const { return n * nvar; }
  Index positions_end() const { return n * (nvar + Dim); }
  Index position(Index i, int a = 0) const { return n * nvar + i * Dim + a; }
  // Volumes block (moving clouds).
  Index volume(Index i) const { return n * (nvar + Dim) + i; }
};

}  // namespace mlsale
