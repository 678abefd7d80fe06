#include "analysis/shear_wave.hpp"

#include <cmath>

namespace mlsale {

template <int Dim>
Real ShearWave<Dim>::wavenumber() const {
  return 2 * M_PI / length;
}

template <int Dim>
Real ShearWave<Dim>::decay(Real t) const {
  const Real k = wavenumber();
  return std::exp(-nu * k * k * t);
}

template <int Dim>
Vec<Dim> ShearWave<Dim>::velocity(const Vec<Dim>& x, Real t) const {
  Vec<Dim> u = Vec<Dim>::Zero();
  u[1] = amplitude * std::sin(wavenumber() * x[0]) * decay(t);
  return u;
}

template <int Dim>
typename Euler<Dim>::Primitive ShearWave<Dim>::primitive(const Vec<Dim>& x, Real t) const {
  return Euler<Dim>::primitive(density, velocity(x, t), p0);
}

template <int Dim>
Real ShearWave<Dim>::velocity_rms(Real t) const {
  return amplitude * decay(t) / std::sqrt(2.0);
}

template struct ShearWave<2>;
template struct ShearWave<3>;

}  // namespace mlsale
