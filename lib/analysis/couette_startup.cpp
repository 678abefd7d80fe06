#include "analysis/couette_startup.hpp"

#include <cmath>

namespace mlsale {

template <int Dim>
Real CouetteStartup<Dim>::velocity(Real y, Real t) const {
  if (t <= 0) return 0;
  const Real H = height;
  Real u = y / H;
  for (int n = 1; n < 400; ++n) {
    const Real e = std::exp(-n * n * M_PI * M_PI * nu * t / (H * H));
    if (e < 1e-17) break;
    u += 2 * (n % 2 ? -1.0 : 1.0) / (n * M_PI) * std::sin(n * M_PI * (y / H)) * e;
  }
  return wall_speed * u;
}

template <int Dim>
typename Euler<Dim>::Primitive CouetteStartup<Dim>::primitive(const Vec<Dim>& x, Real t) const {
  Vec<Dim> u = Vec<Dim>::Zero();
  u[0] = velocity(x[normal], t);
  return Euler<Dim>::primitive(density, u, p0);
}

template struct CouetteStartup<2>;
template struct CouetteStartup<3>;

}  // namespace mlsale
