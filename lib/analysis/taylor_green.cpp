#include "analysis/taylor_green.hpp"

#include <cmath>

namespace mlsale {

template <int Dim>
Real TaylorGreenVortex<Dim>::wavenumber() const {
  return 2 * M_PI / length;
}

template <int Dim>
Real TaylorGreenVortex<Dim>::decay(Real t) const {
  const Real k = wavenumber();
  return std::exp(-2 * k * k * (speed * length * t) / re);  // 2 ν k² t with ν = U L / Re
}

template <int Dim>
Vec<Dim> TaylorGreenVortex<Dim>::velocity(const Vec<Dim>& x, Real t) const {
  const Real k = wavenumber(), F = decay(t);
  Vec<Dim> u = Vec<Dim>::Zero();
  u[0] = speed * std::sin(k * x[0]) * std::cos(k * x[1]) * F;
  u[1] = -speed * std::cos(k * x[0]) * std::sin(k * x[1]) * F;
  return u;
}

template <int Dim>
Real TaylorGreenVortex<Dim>::pressure(const Vec<Dim>& x, Real t) const {
  const Real k = wavenumber(), F = decay(t);
  return p0 +
         0.25 * density * speed * speed * (std::cos(2 * k * x[0]) + std::cos(2 * k * x[1])) * F * F;
}

template <int Dim>
typename Euler<Dim>::Primitive TaylorGreenVortex<Dim>::primitive(const Vec<Dim>& x, Real t) const {
  return Euler<Dim>::primitive(density, velocity(x, t), pressure(x, t));
}

template <int Dim>
Real TaylorGreenVortex<Dim>::velocity_rms(Real t) const {
  return speed * decay(t) * std::sqrt(0.5);
}

template struct TaylorGreenVortex<2>;
template struct TaylorGreenVortex<3>;

}  // namespace mlsale
