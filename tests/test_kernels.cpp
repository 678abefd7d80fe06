#include <catch2/catch.hpp>
#include <cmath>

#include "approx/kernel.hpp"

using namespace mlsale;

namespace {
const KernelType all_kernels[] = {KernelType::wendland_c2, KernelType::wendland_c4,
                                  KernelType::quintic_spline, KernelType::gaussian};

// Midpoint-rule integral of W over a tensor grid covering the support: an independent check of
// the normalisation computed by quadrature in the radial variable.
double lattice_integral(const Kernel& W, int dim, double h) {
  const int n = dim == 3 ? 120 : (dim == 2 ? 800 : 20000);
  const double R = W.kappa() * h, dx = 2 * R / n;
  double sum = 0;
  for (int a = 0; a < n; ++a) {
    const double x = -R + (a + 0.5) * dx;
    if (dim == 1) {
      sum += W.value(std::abs(x), h) * dx;
      continue;
    }
    for (int b = 0; b < n; ++b) {
      const double y = -R + (b + 0.5) * dx;
      if (dim == 2) {
        sum += W.value(std::hypot(x, y), h) * dx * dx;
        continue;
      }
      for (int c = 0; c < n; ++c) {
        const double z = -R + (c + 0.5) * dx;
        sum += W.value(std::sqrt(x * x + y * y + z * z), h) * dx * dx * dx;
      }
    }
  }
  return sum;
}
}  // namespace

TEST_CASE("kernels integrate to one in 1, 2 and 3 dimensions", "[kernel]") {
  for (auto t : all_kernels)
    for (int dim = 1; dim <= 3; ++dim) {
      Kernel W(t, dim);
      INFO(to_string(t) << " dim " << dim);
      CHECK(lattice_integral(W, dim, 0.7) == Approx(1.0).epsilon(dim == 3 ? 2e-3 : 2e-5));
    }
}

TEST_CASE("kernel normalisation matches the published constants", "[kernel]") {
  const double pi = 3.14159265358979323846;
  // Wendland C2 in 2D: 7/(4 pi h^2) (Dehnen & Aly 2012, support 2h); quintic spline in 2D:
  // 7/(478 pi h^2) (Morris 1996); C2 in 3D: 21/(16 pi h^3).
  CHECK(Kernel(KernelType::wendland_c2, 2).normalisation() ==
        Approx(7.0 / (4 * pi)).epsilon(1e-13));
  CHECK(Kernel(KernelType::wendland_c2, 3).normalisation() ==
        Approx(21.0 / (16 * pi)).epsilon(1e-13));
  CHECK(Kernel(KernelType::quintic_spline, 2).normalisation() ==
        Approx(7.0 / (478 * pi)).epsilon(1e-13));
  CHECK(Kernel(KernelType::quintic_spline, 1).normalisation() == Approx(1.0 / 120).epsilon(1e-13));
  // C4 2D: Dehnen & Aly's 9/(pi H^2) for (1-s)^6 (1 + 6s + 35/3 s^2); our shape is 3x that
  // polynomial
  CHECK(Kernel(KernelType::wendland_c4, 2).normalisation() ==
        Approx(3.0 / (4 * pi)).epsilon(1e-13));
}

TEST_CASE("kernel derivative matches central finite differences", "[kernel]") {
  for (auto t : all_kernels)
    for (int dim = 1; dim <= 3; ++dim) {
      Kernel W(t, dim);
      const double h = 0.3;
      for (double q = 0.05; q < W.kappa() - 0.05; q += 0.137) {
        const double r = q * h, e = 1e-6 * h;
        const double fd = (W.value(r + e, h) - W.value(r - e, h)) / (2 * e);
        INFO(to_string(t) << " dim " << dim << " q " << q);
        CHECK(W.derivative(r, h) == Approx(fd).epsilon(1e-6).margin(1e-8 * W.value(0, h) / h));
      }
      CHECK(W.value(W.kappa() * h, h) == 0.0);
      CHECK(W.derivative(0.0, h) == Approx(0.0).margin(1e-12));
    }
}

TEST_CASE("unknown kernel names are rejected with the valid choices", "[kernel]") {
  CHECK_THROWS_WITH(kernel_type_from_string("cubic"), Catch::Contains("wendland_c2"));
}
