#include "analysis/poiseuille_startup.hpp"

#include <cmath>

namespace mlsale {

template <int Dim>
Real PoiseuilleStartup<Dim>::body_force() const {
  return 8 * nu * centreline_speed / (height * height);
}

template <int Dim>
Real PoiseuilleStartup<Dim>::velocity(Real y, Real t) const {
  if (t <= 0) return 0;
  const Real f = body_force(), H = height;
  Real u = f / (2 * nu) * y * (H - y);
  for (int n = 1; n < 800; n += 2) {
    const Real e = std::exp(-n * n * M_PI * M_PI * nu * t / (H * H));
    if (e < 1e-17) break;
    u -= 4 * f * H * H / (nu * std::pow(M_PI * n, 3)) * std::sin(n * M_PI * y / H) * e;
  }
  return u;
}

template <int Dim>
typename Euler<Dim>::Primitive PoiseuilleStartup<Dim>::primitive(const Vec<Dim>& x, Real t) const {
  Vec<Dim> u = Vec<Dim>::Zero();
  u[0] = velocity(x[normal], t);
  return Euler<Dim>::primitive(density, u, p0);
}

template struct PoiseuilleStartup<2>;
template struct PoiseuilleStartup<3>;

}  // namespace mlsale
