#pragma once
// Forces on a body per unit span, from a state and the body's boundary quadrature (points,
// normals from the fluid into the body, weights), with the run's MLS shape functions at those
// points: pressure part  sum_q w_q p_q n_q  and viscous part  -sum_q w_q tau_q . n_q, tau from the
// MLS velocity gradient with the wall value u = 0 imposed by the same penalty as the viscous wall
// flux (docs/viscous.md). Used by the cylinder driver and by the flow driver's body.
#include <vector>

#include "approx/kernel.hpp"
#include "particles/boundary.hpp"
#include "particles/particle_set.hpp"
#include "physics/ideal_gas.hpp"

namespace mlsale {

struct Forces {
  Vec<2> pressure = Vec<2>::Zero(), viscous = Vec<2>::Zero();
};

class BodyForces {
 public:
  // body: the body's quadrature points only; degree and h_over_dx those of the run's scheme.
  BodyForces(Boundary<2> body, const Box<2>& box, KernelType kernel, int degree, Real h_over_dx,
             const IdealGas& gas, Real mu);
  const Boundary<2>& body() const { return body_; }
  const Box<2>& box() const { return box_; }
  const Kernel& kernel() const { return W_; }
  int degree() const { return degree_; }

  // The forces of state s; with shear, also the wall shear t . tau . n at every body point.
  Forces operator()(const ParticleSet<2>& s, std::vector<Real>* shear) const;

 private:
  Boundary<2> body_;
  Box<2> box_;
  Kernel W_;
  int degree_;
  Real h_over_dx_;
  IdealGas gas_;
  Real mu_;
};

}  // namespace mlsale
