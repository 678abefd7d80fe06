// The cloud irregularity that chooses the MLS degree (approx/cloud_regularity.hpp): zero on
// lattices with and without walls, small on smoothly graded clouds, and above the default limit
// of scheme.irregularity_limit on jittered ones; and the degree it selects.
#include <catch2/catch.hpp>
#include <cmath>

#include "approx/cloud_regularity.hpp"
#include "particles/boundary.hpp"
#include "particles/generators.hpp"
#include "scheme/scheme_settings.hpp"

using namespace mlsale;

namespace {

struct Measured {
  double value;
  Index interior;
};

Measured measure_lattice(Index n, Real jitter, bool walls, Real h_over_dx = 1.3) {
  LatticeSpec<2> spec;
  spec.box.periodic = {!walls, !walls};
  spec.n = {n, n};
  spec.h_over_dx = h_over_dx;
  spec.jitter = jitter;
  spec.seed = 7;
  const ParticleSet<2> c = make_lattice(spec);
  std::vector<Vec<2>> points;
  if (walls) {
    std::array<BoundaryCondition<2>, 4> bc{};
    points = make_box_boundary(spec.box, 1.0 / n, c.h[0], bc).point;
  }
  const CloudRegularity r =
      measure_cloud_regularity<2>(spec.box, c.x, c.h, Kernel(KernelType::wendland_c4, 2), points);
  return {r.irregularity, r.interior};
}

// Staggered polar rings graded like the cylinder's cloud (drivers/cylinder.cpp): every ring as
// thick as it is wide along the ring, h = 1.3 times the ring's thickness.
Measured measure_rings(int n_theta) {
  const Real dtheta = 2 * M_PI / n_theta;
  std::vector<Real> face{0.5};
  while (face.back() < 8) face.push_back(face.back() * (1 + dtheta));
  const Index rings = static_cast<Index>(face.size()) - 1;
  Eigen::Matrix<Real, 2, Eigen::Dynamic> x(2, rings * n_theta);
  Eigen::VectorXd h(rings * n_theta);
  Index i = 0;
  for (Index k = 0; k < rings; ++k)
    for (int m = 0; m < n_theta; ++m, ++i) {
      const Real r = 0.5 * (face[k] + face[k + 1]), th = (m + 0.5 * (k % 2)) * dtheta;
      x.col(i) = Vec<2>(r * std::cos(th), r * std::sin(th));
      h[i] = 1.3 * (face[k + 1] - face[k]);
    }
  Box<2> box;
  box.lo = Vec<2>(-10, -10);
  box.hi = Vec<2>(10, 10);
  // The body and the far field cut the supports of the first and last rings.
  std::vector<Vec<2>> points;
  for (int m = 0; m < 4 * n_theta; ++m) {
    const Real th = (m + 0.5) * dtheta / 4;
    points.emplace_back(face.front() * std::cos(th), face.front() * std::sin(th));
    points.emplace_back(face.back() * std::cos(th), face.back() * std::sin(th));
  }
  const CloudRegularity r =
      measure_cloud_regularity<2>(box, x, h, Kernel(KernelType::wendland_c4, 2), points);
  return {r.irregularity, r.interior};
}

}  // namespace

TEST_CASE("cloud irregularity: lattices, graded rings and jittered clouds", "[regularity]") {
  const Real limit = scheme_preset("mls-sph-ale").irregularity_limit;
  for (const bool walls : {false, true}) {
    const Measured m = measure_lattice(24, 0.0, walls);
    // With walls the interior rows next to the cut ones see their nonzero offsets at the edge of
    // the support (5.7e-7 at 24^2), far below any disorder.
    CHECK(m.value < (walls ? 1e-5 : 1e-12));
    CHECK(m.interior > (walls ? 200 : 575));
  }
  for (const int n : {63, 94, 126}) {
    const Measured m = measure_rings(n);
    CHECK(m.value < limit);
  }
  // About 0.19 times the jitter up to 0.25 (0.065 at 0.45), the same at 24^2, 50^2 and 100^2:
  // disorder does not refine away.
  for (const Real j : {0.05, 0.1, 0.25, 0.45}) {
    const Measured coarse = measure_lattice(24, j, true), fine = measure_lattice(64, j, true);
    if (j <= 0.25) CHECK(coarse.value == Approx(0.19 * j).epsilon(0.15));
    CHECK(fine.value == Approx(coarse.value).epsilon(0.1));
    if (j >= 0.1) CHECK(coarse.value > limit);
  }
}

TEST_CASE("cloud irregularity selects the degree of the mls-sph-ale preset", "[regularity]") {
  const SchemeSettings s = scheme_preset("mls-sph-ale");
  CHECK(s.approx.degree == 1);
  CHECK(s.irregular_degree == 2);
  CHECK(s.for_cloud(0.0).approx.degree == 1);
  CHECK(s.for_cloud(s.irregularity_limit).approx.degree == 1);
  const SchemeSettings t = s.for_cloud(2 * s.irregularity_limit);
  CHECK(t.approx.degree == 2);
  CHECK(t.effective_h_over_dx() == Approx(1.6));
  // Presets without an MLS basis or with moving particles keep their degree.
  SchemeSettings moving = s;
  moving.transport = Transport::lagrangian;
  CHECK(moving.for_cloud(1.0).approx.degree == 1);
  for (const char* name : {"fvpm", "sph-ale", "gizmo-mfv", "fpm"})
    CHECK(scheme_preset(name).for_cloud(1.0).approx.degree == scheme_preset(name).approx.degree);
}
