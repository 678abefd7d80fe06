// Walls for moving clouds: the particles of every moving preset stay inside a closed box with
// slip walls while a pressure pulse reflects off them, and a particle placed beyond a wall gives
// a GeometryError naming the particle and the wall (MotionTerm::check_inside). The Sod tube with
// reflecting ends is the other half of this check (driver_sod_moving_* in tests/regression.cmake).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;
using Catch::Matchers::Contains;

namespace {

// A 16^2 cloud jittered by 0.1 in the unit box, slip walls on every side, at rest with a
// Gaussian pressure pulse (amplitude 1 over a background of 1) off the centre.
struct ClosedBox {
  ParticleSet<2> p = testing::unit_cloud<2>(16, 0.1, false, 1.3);
  Box<2> box = testing::unit_box<2>(false);
  Boundary<2> b;
  ClosedBox() {
    std::array<BoundaryCondition<2>, 4> sides{};  // slip walls
    b = make_box_boundary(box, 1.0 / 16, p.h[0], sides);
    const IdealGas gas;
    for (Index i = 0; i < p.size(); ++i) {
      const Vec<2> d = p.x.col(i) - Vec<2>(0.4, 0.45);
      const Real pr = 1 + std::exp(-d.squaredNorm() / 0.02);
      p.U.col(i) = Model::to_conserved(Model::primitive(1.0, Vec<2>::Zero(), pr), gas);
    }
  }
};

// The moving presets as scheme_from_parameters resolves them (mls-sph-ale: closed areas when
// its particles move).
SchemeSettings moving(const std::string& preset) {
  SchemeSettings s = scheme_preset(preset);
  if (preset == "mls-sph-ale") {
    s.transport = Transport::lagrangian;
    s.area = AreaForm::closed;
  }
  if (s.reconstruction != Reconstruction::first_order) s.limiter = Limiter::barth_jespersen;
  return s;
}

}  // namespace

TEST_CASE("moving presets keep every particle inside a closed box with slip walls", "[walls]") {
  for (const std::string preset : {"fvpm", "sph-ale", "gizmo-mfv", "mls-sph-ale"}) {
    INFO(preset);
    const ClosedBox c;
    SemiDiscreteOperator<2> op(c.p, c.box, c.b, moving(preset), {IdealGas()});
    std::vector<Real> y = op.initial_state(), y1(y.size()), f(y.size());
    const auto mass0 = op.totals(y.data())[0];
    // SSP-RK3 (Shu-Osher) at half the advective limit, to t = 0.5: the pulse reaches every wall
    // and reflects (sound speed 1.2 to 1.7, the nearest wall 0.4 away).
    Real t = 0;
    Real closest = 1;  // smallest distance of a particle to a wall, in particle spacings
    while (t < 0.5) {
      const Real dt = std::min(0.5 * op.explicit_stable_dt(t, y.data()), 0.5 - t);
      op.rhs_explicit(t, y.data(), f.data());
      for (std::size_t k = 0; k < y.size(); ++k) y1[k] = y[k] + dt * f[k];
      op.rhs_explicit(t + dt, y1.data(), f.data());
      for (std::size_t k = 0; k < y.size(); ++k) y1[k] = 0.75 * y[k] + 0.25 * (y1[k] + dt * f[k]);
      op.rhs_explicit(t + 0.5 * dt, y1.data(), f.data());
      for (std::size_t k = 0; k < y.size(); ++k) y[k] = y[k] / 3 + 2.0 / 3 * (y1[k] + dt * f[k]);
      t += dt;
      op.check_state(t, y.data());
      const ParticleSet<2> s = op.particles_of(y.data());
      for (Index i = 0; i < s.size(); ++i)
        for (int k = 0; k < 2; ++k)
          closest = std::min({closest, 16 * s.x(k, i), 16 * (1 - s.x(k, i))});
    }
    INFO("closest approach to a wall " << closest << " spacings");
    CHECK(closest > 0);  // every particle inside at every step
    CHECK(std::abs(op.totals(y.data())[0] / mass0 - 1) < 1e-12);
  }
}

TEST_CASE("a particle beyond a wall is a GeometryError naming the particle and the wall",
          "[walls]") {
  const ClosedBox c;
  SemiDiscreteOperator<2> op(c.p, c.box, c.b, moving("fvpm"), {IdealGas()});
  std::vector<Real> y = op.initial_state(), f(y.size());
  const StateLayout<2> L(c.p.size(), true);
  y[L.position(37, 0)] = 1.01;  // particle 37 beyond the wall x = 1
  try {
    op.rhs_explicit(0, y.data(), f.data());
    FAIL("no GeometryError");
  } catch (const GeometryError& e) {
    CHECK_THAT(e.what(), Contains("particle 37") && Contains("wall x = 1"));
  }
  y = op.initial_state();
  y[L.position(3, 1)] = -0.002;  // particle 3 below the wall y = 0
  CHECK_THROWS_WITH(op.rhs_explicit(0, y.data(), f.data()),
                    Contains("particle 3 ") && Contains("wall y = 0"));
}
