#include "analysis/shock_tube.hpp"

namespace mlsale {

template <int Dim>
ShockTube<Dim>::ShockTube(const Primitive1& left, const Primitive1& right, Real gamma, Real x0)
    : left_(left), right_(right), gamma_(gamma), x0_(x0), exact_(left, right, gamma) {}

template <int Dim>
typename Euler<Dim>::Primitive ShockTube<Dim>::primitive(const Vec<Dim>& x, Real t) const {
  const Primitive1 q = t > 0 ? exact_.sample((x[0] - x0_) / t) : (x[0] < x0_ ? left_ : right_);
  Vec<Dim> u = Vec<Dim>::Zero();
  u[0] = q[1];
  return Euler<Dim>::primitive(q[0], u, q[2]);
}

template class ShockTube<1>;
template class ShockTube<2>;
template class ShockTube<3>;

}  // namespace mlsale
