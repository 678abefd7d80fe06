#include "approx/kernel.hpp"

#include <cmath>
#include <vector>

#include "core/errors.hpp"

namespace mlsale {

namespace {

constexpr Real pi = 3.14159265358979323846;

// Gauss–Legendre nodes on [-1, 1] (20 points; exact for polynomials of degree 39).
// Legendre polynomial P_n(z) and its derivative, by the three-term recurrence.
void legendre(int n, Real z, Real& p, Real& dp) {
  Real p0 = 1, p1 = z;
  for (int k = 2; k <= n; ++k) {
    const Real p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  dp = n * (z * p1 - p0) / (z * z - 1);
}

void gauss_legendre(int n, std::vector<Real>& x, std::vector<Real>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    Real z = std::cos(pi * (i + 0.75) / (n + 0.5)), p = 0, dp = 1;
    for (int it = 0; it < 100; ++it) {  // Newton on P_n
      legendre(n, z, p, dp);
      const Real dz = p / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    legendre(n, z, p, dp);
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

Real surface_measure(int dim) { return dim == 1 ? 2.0 : (dim == 2 ? 2 * pi : 4 * pi); }

}  // namespace

KernelType kernel_type_from_string(const std::string& name) {
  if (name == "wendland_c2") return KernelType::wendland_c2;
  if (name == "wendland_c4") return KernelType::wendland_c4;
  if (name == "quintic_spline") return KernelType::quintic_spline;
  if (name == "gaussian") return KernelType::gaussian;
  throw ConfigError("unknown kernel '" + name +
                    "'; choose one of wendland_c2, wendland_c4, quintic_spline, gaussian");
}

std::string to_string(KernelType t) {
  switch (t) {
    case KernelType::wendland_c2:
      return "wendland_c2";
    case KernelType::wendland_c4:
      return "wendland_c4";
    case KernelType::quintic_spline:
      return "quintic_spline";
    case KernelType::gaussian:
      return "gaussian";
  }
  return "?";
}

Kernel::Kernel(KernelType type, int dim) : type_(type), dim_(dim), norm_(1) {
  if (dim < 1 || dim > 3) throw ConfigError("kernel dimension must be 1, 2 or 3");
  switch (type) {
    case KernelType::wendland_c2:
    case KernelType::wendland_c4:
      kappa_ = 2;
      break;
    case KernelType::quintic_spline:
    case KernelType::gaussian:
      kappa_ = 3;
      break;
  }
  // norm = 1 / (S_d ∫_0^kappa shape(q) q^(d-1) dq), integrated piecewise between the shape's
  // breakpoints (unit spacing) with Gauss–Legendre, exact for the polynomial kernels.
  std::vector<Real> gx, gw;
  gauss_legendre(20, gx, gw);
  Real integral = 0;
  for (int seg = 0; seg < static_cast<int>(kappa_); ++seg) {
    for (std::size_t a = 0; a < gx.size(); ++a) {
      const Real q = seg + 0.5 * (gx[a] + 1);
      integral += 0.5 * gw[a] * shape(q) * std::pow(q, dim - 1);
    }
  }
  norm_ = 1.0 / (surface_measure(dim) * integral);
}

Real Kernel::shape(Real q) const {
  if (q < 0) q = -q;
  switch (type_) {
    case KernelType::wendland_c2: {
      if (q >= 2) return 0;
      const Real s = q / 2, t = 1 - s;
      if (dim_ == 1) return t * t * t * (3 * s + 1);
      return t * t * t * t * (4 * s + 1);
    }
    case KernelType::wendland_c4: {
      if (q >= 2) return 0;
      const Real s = q / 2, t = 1 - s;
      const Real t2 = t * t, t4 = t2 * t2;
      if (dim_ == 1) return t4 * t * (8 * s * s + 5 * s + 1);
      return t4 * t2 * (35 * s * s + 18 * s + 3);
    }
    case KernelType::quintic_spline: {
      if (q >= 3) return 0;
      auto p5 = [](Real a) { return a * a * a * a * a; };
      Real v = p5(3 - q);
      if (q < 2) v -= 6 * p5(2 - q);
      if (q < 1) v += 15 * p5(1 - q);
      return v;
    }
    case KernelType::gaussian: {
      // Truncated at 3h; the normalisation accounts for the truncation exactly.
      if (q >= 3) return 0;
      return std::exp(-q * q);
    }
  }
  return 0;
}

Real Kernel::dshape(Real q) const {
  const Real sign = q < 0 ? -1 : 1;
  if (q < 0) q = -q;
  Real d = 0;
  switch (type_) {
    case KernelType::wendland_c2: {
      if (q >= 2) return 0;
      const Real s = q / 2, t = 1 - s;
      // d/dq = (1/2) d/ds
      if (dim_ == 1)
        d = 0.5 * (-3 * t * t * (3 * s + 1) + 3 * t * t * t);
      else
        d = 0.5 * (-20 * s * t * t * t);
      break;
    }
    case KernelType::wendland_c4: {
      if (q >= 2) return 0;
      const Real s = q / 2, t = 1 - s;
      const Real t2 = t * t, t4 = t2 * t2;
      if (dim_ == 1)
        d = 0.5 * (-5 * t4 * (8 * s * s + 5 * s + 1) + t4 * t * (16 * s + 5));
      else
        d = 0.5 * (-6 * t4 * t * (35 * s * s + 18 * s + 3) + t4 * t2 * (70 * s + 18));
      break;
    }
    case KernelType::quintic_spline: {
      if (q >= 3) return 0;
      auto p4 = [](Real a) { return a * a * a * a; };
      d = -5 * p4(3 - q);
      if (q < 2) d += 30 * p4(2 - q);
      if (q < 1) d -= 75 * p4(1 - q);
      break;
    }
    case KernelType::gaussian: {
      if (q >= 3) return 0;
      d = -2 * q * std::exp(-q * q);
      break;
    }
  }
  return sign * d;
}

}  // namespace mlsale
