#pragma once
// What every term of the semi-discrete operator reads during one evaluation: the settings, the
// material data, the geometry of the current positions, the particles (positions, volumes, h,
// conserved variables U), their primitive variables and transport velocities, and the layout of
// the ODE state the term writes into. The operator builds it; the terms own only their own
// work arrays.
#include "particles/particle_set.hpp"
#include "scheme/scheme_settings.hpp"
#include "semidiscrete/flow_physics.hpp"
#include "semidiscrete/geometry.hpp"
#include "semidiscrete/state_layout.hpp"

namespace mlsale {

template <int Dim>
struct TermContext {
  static constexpr int nvar = Dim + 2;
  using Prims = Eigen::Matrix<Real, nvar, Eigen::Dynamic>;
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  const SchemeSettings& scheme;
  const FlowPhysics<Dim>& physics;
  const Geometry<Dim>& geom;
  const ParticleSet<Dim>& particles;
  const Prims& prim;   // primitive variables (rho, u, p) per particle
  const Positions& w;  // transport velocities (zero on fixed clouds), MotionTerm
  StateLayout<Dim> layout;
};

}  // namespace mlsale
