#include "analysis/duct_startup.hpp"

#include <algorithm>
#include <cmath>

namespace mlsale {

namespace {

// u_s ν / (f H²) at (a, b) = (η/H, ζ/H) ∈ [0, 1]², the single series of the header with its
// hyperbolic factor along b. cosh(nπ(b − 1/2)) / cosh(nπ/2) is written with decaying
// exponentials, exp(−nπ(1/2 − |b − 1/2|)) (1 + e^{−2nπ|b − 1/2|}) / (1 + e^{−nπ}), which do not
// overflow.
Real steady_series(Real a, Real b) {
  const Real c = std::abs(b - 0.5);
  Real u = 0.5 * a * (1 - a);
  for (int n = 1; n < 200000; n += 2) {
    const Real decay = std::exp(-n * M_PI * (0.5 - c));
    const Real amp = 4 / std::pow(M_PI * n, 3);
    if (amp * decay < 1e-18) break;
    const Real ratio = decay * (1 + std::exp(-2 * n * M_PI * c)) / (1 + std::exp(-n * M_PI));
    u -= amp * std::sin(n * M_PI * a) * ratio;
  }
  return u;
}

// Σ_{m, n odd} g(m, n) exp(−π² (m² + n²) s), stopping where the factor drops below 1e-17.
template <class G>
Real transient_sum(Real s, G g) {
  Real sum = 0;
  for (int m = 1; m < 800; m += 2) {
    if (std::exp(-M_PI * M_PI * (m * m + 1) * s) < 1e-17) break;
    for (int n = 1; n < 800; n += 2) {
      const Real e = std::exp(-M_PI * M_PI * (m * m + n * n) * s);
      if (e < 1e-17) break;
      sum += g(m, n) * e;
    }
  }
  return sum;
}

}  // namespace

Real DuctStartup::centreline_coefficient() { return steady_series(0.5, 0.5); }

Real DuctStartup::flow_rate_coefficient() {
  Real s = 0;
  for (int n = 1; n < 2000; n += 2) s += std::tanh(n * M_PI / 2) / std::pow(n, 5);
  return 1.0 / 12 - 16 / std::pow(M_PI, 5) * s;
}

Real DuctStartup::body_force() const {
  return centreline_speed * nu / (centreline_coefficient() * height * height);
}

Real DuctStartup::steady_velocity(Real y, Real z) const {
  const Real a = y / height + 0.5, b = z / height + 0.5;
  // Hyperbolic factor along the coordinate nearer the centre (the faster series).
  const Real s = std::abs(b - 0.5) <= std::abs(a - 0.5) ? steady_series(a, b) : steady_series(b, a);
  return body_force() * height * height / nu * s;
}

Real DuctStartup::velocity(Real y, Real z, Real t) const {
  if (t <= 0) return 0;
  const Real a = y / height + 0.5, b = z / height + 0.5;
  const Real tr = transient_sum(nu * t / (height * height), [&](int m, int n) {
    return 16 / (std::pow(M_PI, 4) * m * n * (m * m + n * n)) * std::sin(m * M_PI * a) *
           std::sin(n * M_PI * b);
  });
  return steady_velocity(y, z) - body_force() * height * height / nu * tr;
}

Real DuctStartup::flow_rate(Real t) const {
  if (t <= 0) return 0;
  const Real tr = transient_sum(nu * t / (height * height), [](int m, int n) {
    return 64 / (std::pow(M_PI, 6) * m * m * n * n * (m * m + n * n));
  });
  return body_force() * std::pow(height, 4) / nu * (flow_rate_coefficient() - tr);
}

Euler<3>::Primitive DuctStartup::primitive(const Vec<3>& x, Real t) const {
  return Euler<3>::primitive(density, Vec<3>(velocity(x[1], x[2], t), 0, 0), p0);
}

}  // namespace mlsale
