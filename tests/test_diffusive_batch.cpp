// The diffusive pair table and its batched kernel (diffusive_term_batch.hpp) against the
// per-pair loop it replaces: the implicit right-hand side must have the same bits, for both
// interface forms, both flux forms, both viscosity laws, 2D (four pairs in vector lanes, with a
// partial last batch) and 3D (one lane), fixed and moving clouds, separate viscous areas, and a
// walled channel (the pair sum beside the wall rows).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/bitwise.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

namespace {

// A smooth random state with strong velocity and temperature variations, so that every flux
// component and both terms of the compact correction are far from zero.
template <int Dim>
void rough_state(ParticleSet<Dim>& p, const IdealGas& gas, unsigned seed) {
  using Model = Euler<Dim>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u01(0, 1);
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    const Real rho = 1 + 0.5 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y) + 0.3 * u01(rng);
    const Real pr = 1 + 0.4 * std::cos(2 * M_PI * (x + y)) + 0.3 * u01(rng);
    Vec<Dim> u;
    for (int a = 0; a < Dim; ++a)
      u[a] = std::cos(2 * M_PI * (a + 1) * y + a) - 0.7 * std::sin(2 * M_PI * x) + u01(rng) - 0.5;
    p.U.col(i) = Model::to_conserved(Model::primitive(rho, u, pr), gas);
  }
}

template <int Dim>
std::vector<Real> rhs(const ParticleSet<Dim>& p, const Box<Dim>& box, const Boundary<Dim>& walls,
                      const SchemeSettings& s, const FlowPhysics<Dim>& phys, bool batched) {
  DiffusiveTerm<Dim>::batched_kernels = batched;
  SemiDiscreteOperator<Dim> op(p, box, walls, s, phys);
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_implicit(0.0, y.data(), f.data());
  if (s.transport != Transport::eulerian) {
    // a moved cloud: the table must follow the geometry update
    for (Index i = 0; i < op.layout().n; ++i)
      for (int a = 0; a < Dim; ++a) y[op.layout().position(i, a)] += 1e-3 * std::sin(7.0 * i + a);
    op.rhs_implicit(0.0, y.data(), f.data());
  }
  DiffusiveTerm<Dim>::batched_kernels = true;
  return f;
}

template <int Dim>
FlowPhysics<Dim> physics(bool sutherland) {
  FlowPhysics<Dim> phys{IdealGas{}};
  phys.mu = 0.03;
  phys.bulk_ratio = 0.2;
  if (sutherland) {
    phys.viscosity_law = ViscosityLaw::sutherland;
    phys.T_ref = 2.0;
    phys.sutherland_S = 0.4;
  }
  return phys;
}

}  // namespace

TEST_CASE("diffusive batched kernel: the same bits as the per-pair loop (2D)", "[viscous]") {
  auto p = testing::unit_cloud<2>(23, 0.3, true, 1.3);  // 529 particles
  rough_state(p, IdealGas{}, 3);
  for (auto vf : {ViscousFlux::compact, ViscousFlux::average})
    for (auto flux : {FluxForm::g_minus_fi, FluxForm::g})
      for (bool suth : {false, true})
        for (auto tr : {Transport::eulerian, Transport::lagrangian}) {
          SchemeSettings s;
          s.viscous_flux = vf;
          s.flux = flux;
          s.transport = tr;
          CAPTURE(static_cast<int>(vf), to_string(flux), suth, to_string(tr));
          const auto phys = physics<2>(suth);
          const auto a = rhs(p, testing::unit_box<2>(true), Boundary<2>{}, s, phys, true);
          const auto b = rhs(p, testing::unit_box<2>(true), Boundary<2>{}, s, phys, false);
          CHECK(testing::differing_entries(a, b) == 0);
        }
}

TEST_CASE("diffusive batched kernel: separate viscous areas and walls", "[viscous]") {
  auto c = testing::channel_strip(15);
  rough_state(c.particles, IdealGas{}, 8);
  for (bool separate : {false, true}) {
    SchemeSettings s;
    if (separate) s.viscous_area = AreaForm::consistent;
    CAPTURE(separate);
    const auto phys = physics<2>(false);
    const auto a = rhs(c.particles, c.spec.box, c.walls, s, phys, true);
    const auto b = rhs(c.particles, c.spec.box, c.walls, s, phys, false);
    CHECK(testing::differing_entries(a, b) == 0);
  }
}

TEST_CASE("diffusive batched kernel: the same bits as the per-pair loop (3D)", "[viscous]") {
  auto p = testing::unit_cloud<3>(7, 0.3, true, 1.3);
  rough_state(p, IdealGas{}, 5);
  for (auto vf : {ViscousFlux::compact, ViscousFlux::average})
    for (bool suth : {false, true}) {
      SchemeSettings s;
      s.viscous_flux = vf;
      CAPTURE(static_cast<int>(vf), suth);
      const auto phys = physics<3>(suth);
      const auto a = rhs(p, testing::unit_box<3>(true), Boundary<3>{}, s, phys, true);
      const auto b = rhs(p, testing::unit_box<3>(true), Boundary<3>{}, s, phys, false);
      CHECK(testing::differing_entries(a, b) == 0);
    }
}
