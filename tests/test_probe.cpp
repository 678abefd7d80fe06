// Probes (MLS interpolation at arbitrary points): exact for polynomials up to the basis degree
// on jittered clouds with truncated supports at walls, and a clear error outside the cloud.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/probe.hpp"
#include "core/errors.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

TEST_CASE("interpolate_at reproduces polynomials of the basis degree", "[probe]") {
  for (int degree : {1, 2}) {
    auto p = testing::unit_cloud<2>(20, 0.3, false, degree == 1 ? 1.3 : 1.6, 3);
    auto f = [&](const Vec<2>& x) {
      const Real lin = 0.3 + 1.7 * x[0] - 0.9 * x[1];
      return degree == 1 ? lin : lin + 2.1 * x[0] * x[0] - 1.3 * x[0] * x[1] + 0.7 * x[1] * x[1];
    };
    Eigen::MatrixXd values(2, p.size());
    for (Index i = 0; i < p.size(); ++i) {
      values(0, i) = f(p.x.col(i));
      values(1, i) = 1.0;
    }
    std::vector<Vec<2>> pts = {{0.5, 0.5}, {0.0, 0.0}, {1.0, 0.37}, {0.123, 0.987}, {0.5, 1.0}};
    const Kernel W(KernelType::wendland_c4, 2);
    const Eigen::MatrixXd v =
        interpolate_at<2>(p.x, p.h, testing::unit_box<2>(false), W, degree, values, pts);
    for (std::size_t q = 0; q < pts.size(); ++q) {
      INFO("degree " << degree << " at (" << pts[q].transpose() << ")");
      CHECK(std::abs(v(0, static_cast<Index>(q)) - f(pts[q])) < 1e-10);
      CHECK(std::abs(v(1, static_cast<Index>(q)) - 1.0) < 1e-12);  // partition of unity
    }
  }
}

TEST_CASE("interpolate_at outside the cloud names the point", "[probe]") {
  auto p = testing::unit_cloud<2>(10, 0.0, false, 1.3);
  Eigen::MatrixXd values = Eigen::MatrixXd::Ones(1, p.size());
  const Kernel W(KernelType::wendland_c4, 2);
  Box<2> big = testing::unit_box<2>(false);
  big.lo = Vec<2>(-2, -2);
  big.hi = Vec<2>(3, 3);
  CHECK_THROWS_AS(interpolate_at<2>(p.x, p.h, big, W, 1, values, {Vec<2>(2.5, 2.5)}),
                  GeometryError);
}
