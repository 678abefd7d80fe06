// The steady-state contract of SemiDiscreteOperator (ode_system.hpp, after check_state): the
// approximate Jacobian P of R = f_E + f_I against central differences of R (exact for the
// first-order scheme), its pattern, the local pseudo-time steps and the mass projection.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

namespace {

// Random smooth state: a few Fourier modes with random amplitudes and phases in every variable
// (density and pressure 1 +- 0.6 at most, velocities up to ~1.5: Mach numbers 0 to ~1).
template <int Dim>
void random_smooth_state(ParticleSet<Dim>& p, const IdealGas& gas, unsigned seed) {
  using Model = Euler<Dim>;
  constexpr int nvar = Dim + 2;
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<Real> U(-1, 1);
  Real a[nvar][3], ph[nvar][3];
  for (int v = 0; v < nvar; ++v)
    for (int m = 0; m < 3; ++m) {
      a[v][m] = U(gen);
      ph[v][m] = 3 * U(gen);
    }
  auto f = [&](int v, const Vec<Dim>& x) {
    Real s = 0;
    for (int m = 0; m < 3; ++m) {
      Real arg = ph[v][m] + 2 * M_PI * (m + 1) * x[0];
      for (int d = 1; d < Dim; ++d) arg += 2 * M_PI * ((m + d) % 2) * x[d];
      s += a[v][m] * std::sin(arg);
    }
    return s;
  };
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<Dim> x = p.x.col(i);
    Vec<Dim> u;
    for (int d = 0; d < Dim; ++d) u[d] = 0.5 * f(1 + d, x);
    const auto q = Model::primitive(1 + 0.2 * f(0, x), u, 1 + 0.2 * f(nvar - 1, x));
    p.U.col(i) = Model::to_conserved(q, gas);
  }
}

// R = f_E + f_I at y.
template <int Dim>
void residual(SemiDiscreteOperator<Dim>& op, const std::vector<Real>& y, std::vector<Real>& r,
              std::vector<Real>& work) {
  op.rhs_explicit(0.0, y.data(), r.data());
  if (!op.has_implicit()) return;
  op.rhs_implicit(0.0, y.data(), work.data());
  for (std::size_t k = 0; k < r.size(); ++k) r[k] += work[k];
}

// Dense d R / d y by central differences (truncation ~1e-12, cancellation ~1e-10 of max |J|).
template <int Dim>
Eigen::MatrixXd fd_jacobian(SemiDiscreteOperator<Dim>& op, std::vector<Real> y) {
  const Index n = op.size();
  std::vector<Real> fp(n), fm(n), work(n);
  Eigen::MatrixXd J(n, n);
  for (Index c = 0; c < n; ++c) {
    const Real y0 = y[c];
    const Real eps = 1e-6 * std::max(std::abs(y0), 1e-2);
    y[c] = y0 + eps;
    residual(op, y, fp, work);
    const Real step = y[c];
    y[c] = y0 - eps;
    residual(op, y, fm, work);
    const Real h = step - y[c];
    y[c] = y0;
    for (Index r = 0; r < n; ++r) J(r, c) = (fp[r] - fm[r]) / h;
  }
  return J;
}

Eigen::MatrixXd dense(const CsrMatrix& J) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.rows, J.cols);
  for (Index r = 0; r < J.rows; ++r)
    for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k) D(r, J.col[k]) = J.val[k];
  return D;
}

// P's Riemann-flux derivatives are forward differences (advective_jacobian.cpp): their truncation
// error is ~1e-8 of max |J| where the fluxes are smooth, and reached 1.5e-6 at one pair of the
// periodic cloud with Roe (a jump |du_n| ~ 1.7 c between neighbours, large d^2 G / dq^2). A
// missing term or a wrong chain rule shows at 1e-3 and above.
constexpr Real tolerance = 1e-5;

struct Comparison {
  Real worst_abs = 0;  // max |FD - P| / max |FD|
  Index worst_row = -1, worst_col = -1;
  Real worst_fd = 0, worst_p = 0;
  Index outside = 0;  // FD nonzeros outside P's pattern
  Real rel_frobenius = 0;
  Real worst_diag_block = 0;  // max_i |D_ii(FD) - D_ii(P)|_F / |D_ii(FD)|_F
  Real mean_diag_block = 0;   // its mean over particles
  Index entries = 0;          // nonzeros of P's pattern
};

template <int Dim>
Comparison compare(SemiDiscreteOperator<Dim>& op) {
  constexpr int nvar = Dim + 2;
  const auto y = op.initial_state();
  const CsrMatrix& pattern = op.steady_jacobian_pattern();
  CsrMatrix P;
  op.steady_jacobian(y.data(), P);
  REQUIRE(P.row_ptr == pattern.row_ptr);
  const Eigen::MatrixXd Jfd = fd_jacobian(op, y), Jp = dense(P);
  const Real scale = Jfd.cwiseAbs().maxCoeff();
  Comparison out;
  out.entries = P.nnz();
  std::vector<char> in;
  for (Index r = 0; r < Jfd.rows(); ++r) {
    in.assign(Jfd.cols(), 0);
    for (Index k = pattern.row_ptr[r]; k < pattern.row_ptr[r + 1]; ++k) in[pattern.col[k]] = 1;
    for (Index c = 0; c < Jfd.cols(); ++c) {
      if (std::abs(Jfd(r, c)) > 1e-9 * scale && !in[c]) ++out.outside;
      const Real e = std::abs(Jfd(r, c) - Jp(r, c)) / scale;
      if (e > out.worst_abs) {
        out.worst_abs = e;
        out.worst_row = r;
        out.worst_col = c;
        out.worst_fd = Jfd(r, c);
        out.worst_p = Jp(r, c);
      }
    }
  }
  out.rel_frobenius = (Jfd - Jp).norm() / Jfd.norm();
  for (Index i = 0; i < op.particles(); ++i) {
    const auto bf = Jfd.block(i * nvar, i * nvar, nvar, nvar);
    const auto bp = Jp.block(i * nvar, i * nvar, nvar, nvar);
    const Real e = (bf - bp).norm() / bf.norm();
    out.worst_diag_block = std::max(out.worst_diag_block, e);
    out.mean_diag_block += e / static_cast<Real>(op.particles());
  }
  return out;
}

FlowPhysics<2> physics2(bool viscous) {
  FlowPhysics<2> ph;
  if (viscous) {
    ph.mu = 0.05;
    ph.prandtl = 0.7;
  }
  return ph;
}

enum class CloudKind { cavity, periodic, open };
const char* name(CloudKind k) {
  return k == CloudKind::cavity ? "cavity" : k == CloudKind::periodic ? "periodic" : "open";
}

// Small jittered 2D clouds: a cavity (no-slip walls, moving lid, one isothermal wall), a periodic
// square, and an open box (inflow left, outflow right, far field below, a slip wall above).
struct Cloud2 {
  ParticleSet<2> p;
  Box<2> box;
  Boundary<2> b;
};
Cloud2 make_cloud(CloudKind kind, Index n = 8, unsigned seed = 5) {
  Cloud2 c;
  const bool periodic = kind == CloudKind::periodic;
  c.p = testing::unit_cloud<2>(n, 0.3, periodic, 1.3, 11);
  random_smooth_state(c.p, IdealGas{}, seed);
  c.box = testing::unit_box<2>(periodic);
  if (periodic) return c;
  std::array<BoundaryCondition<2>, 4> sides{};
  if (kind == CloudKind::cavity) {
    for (auto& s : sides) s.type = BoundaryType::no_slip_wall;
    sides[3].velocity = Vec<2>(1.0, 0.0);  // the lid
    sides[2].temperature = 1.1;            // isothermal bottom, the others adiabatic
  } else {
    sides[0].type = BoundaryType::inflow;  // x = 0
    sides[0].density = 1.1;
    sides[0].velocity = Vec<2>(0.3, 0.05);
    sides[1].type = BoundaryType::outflow;  // x = 1
    sides[1].pressure = 0.9;
    sides[2].type = BoundaryType::far_field;  // y = 0
    sides[2].density = 0.95;
    sides[2].velocity = Vec<2>(0.2, -0.1);
    sides[2].pressure = 1.05;
    sides[3].type = BoundaryType::slip_wall;  // y = 1
  }
  c.b = make_box_boundary(c.box, 1.0 / n, c.p.h[0], sides);
  return c;
}

SchemeSettings first_order(RiemannSolver rs, FluxForm ff, LowMachFix lm, AreaForm area) {
  SchemeSettings s;
  s.reconstruction = Reconstruction::first_order;
  s.riemann = rs;
  s.flux = ff;
  s.low_mach = lm;
  s.area = area;
  if (area == AreaForm::collocation) s.evolve_volume = false;  // FPM carries no volumes
  return s;
}

std::string lm_name(LowMachFix lm) { return to_string(lm); }

}  // namespace

TEST_CASE("steady Jacobian of the first-order scheme equals d R / d y (2D)", "[steady]") {
  // Every cloud x solver x flux form x low-Mach fix x (inviscid, viscous), antisymmetric areas;
  // the collocation areas (each row solves its own pairs) on a subset.
  Real worst_overall = 0;
  int variants = 0;
  for (CloudKind kind : {CloudKind::cavity, CloudKind::periodic, CloudKind::open}) {
    const Cloud2 cl = make_cloud(kind);
    for (RiemannSolver rs : {RiemannSolver::rusanov, RiemannSolver::hllc, RiemannSolver::roe})
      for (FluxForm ff : {FluxForm::g_minus_fi, FluxForm::g})
        for (LowMachFix lm : {LowMachFix::none, LowMachFix::thornber, LowMachFix::thornber_pairs})
          for (bool viscous : {false, true})
            for (AreaForm area : {AreaForm::antisymmetric, AreaForm::collocation}) {
              // collocation (Eq. 113) is a g_minus_fi form only; without walls thornber_pairs
              // is thornber
              if (area == AreaForm::collocation &&
                  (lm == LowMachFix::thornber_pairs || !viscous || ff == FluxForm::g))
                continue;
              if (kind == CloudKind::periodic && lm == LowMachFix::thornber_pairs) continue;
              SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b, first_order(rs, ff, lm, area),
                                         physics2(viscous));
              REQUIRE(op.has_steady_jacobian());
              const Comparison r = compare(op);
              ++variants;
              worst_overall = std::max(worst_overall, r.worst_abs);
              INFO(name(kind) << " " << to_string(rs) << " " << to_string(ff) << " " << lm_name(lm)
                              << " " << to_string(area) << (viscous ? " viscous" : " inviscid")
                              << ": max |FD - P| / max|J| " << r.worst_abs << " at (" << r.worst_row
                              << ", " << r.worst_col << ") fd " << r.worst_fd << " P " << r.worst_p
                              << ", outside " << r.outside << ", nnz " << r.entries);
              CHECK(r.worst_abs < tolerance);
              CHECK(r.outside == 0);
              std::printf("steady P vs FD  %-8s %-7s %-10s %-14s %-13s %-8s  %.2e\n", name(kind),
                          to_string(rs), to_string(ff).c_str(), lm_name(lm).c_str(),
                          to_string(area).c_str(), viscous ? "viscous" : "inviscid", r.worst_abs);
            }
  }
  std::printf("steady P vs FD: %d variants, worst max|FD - P| / max|J| = %.2e\n", variants,
              worst_overall);
}

TEST_CASE("steady Jacobian: the same bits on 1 and 2 threads", "[steady]") {
  for (AreaForm area : {AreaForm::antisymmetric, AreaForm::collocation}) {
    const Cloud2 cl = make_cloud(CloudKind::cavity);
    SemiDiscreteOperator<2> op(
        cl.p, cl.box, cl.b,
        first_order(RiemannSolver::hllc, FluxForm::g_minus_fi, LowMachFix::thornber, area),
        physics2(true));
    const auto y = op.initial_state();
    const int threads = omp_get_max_threads();
    CsrMatrix P1, P2;
    omp_set_num_threads(1);
    op.steady_jacobian(y.data(), P1);
    omp_set_num_threads(2);
    op.steady_jacobian(y.data(), P2);
    omp_set_num_threads(threads);
    CHECK(P1.val == P2.val);
  }
}

TEST_CASE("steady Jacobian with a body force", "[steady]") {
  const Cloud2 cl = make_cloud(CloudKind::cavity);
  FlowPhysics<2> ph = physics2(true);
  ph.body_force = Vec<2>(0.3, -1.2);
  SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b,
                             first_order(RiemannSolver::hllc, FluxForm::g_minus_fi,
                                         LowMachFix::thornber, AreaForm::antisymmetric),
                             ph);
  const Comparison r = compare(op);
  INFO("max |FD - P| / max|J| " << r.worst_abs << " at (" << r.worst_row << ", " << r.worst_col
                                << ") fd " << r.worst_fd << " P " << r.worst_p);
  CHECK(r.worst_abs < tolerance);
  CHECK(r.outside == 0);
}

TEST_CASE("steady Jacobian of the reconstructed default scheme approximates d R / d y",
          "[steady]") {
  // P stays first order: against the Jacobian of the linearly reconstructed fluxes it is an
  // approximation (reported, not asserted tightly). Viscous: P's pattern holds the two-ring,
  // which the reconstruction's gradients reach, so it still covers every nonzero of d R / d y.
  for (CloudKind kind : {CloudKind::cavity, CloudKind::periodic, CloudKind::open}) {
    const Cloud2 cl = make_cloud(kind);
    SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b, SchemeSettings{}, physics2(true));
    const Comparison r = compare(op);
    std::printf(
        "steady P (first order) vs FD of the default scheme, %-8s: |FD - P|_F / |FD|_F = %.3f, "
        "max|FD - P| / max|J| = %.3f, diagonal blocks: mean %.3f, worst %.3f\n",
        name(kind), r.rel_frobenius, r.worst_abs, r.mean_diag_block, r.worst_diag_block);
    INFO(name(kind) << ": relative Frobenius " << r.rel_frobenius << ", worst diagonal block "
                    << r.worst_diag_block);
    CHECK(r.outside == 0);
    CHECK(r.mean_diag_block < 0.3);
    CHECK(r.worst_diag_block < 1.0);
  }
}

TEST_CASE("steady Jacobian in 3D: periodic viscous cube, first order", "[steady]") {
  auto p = testing::unit_cloud<3>(5, 0.3, true, 1.2, 5);
  random_smooth_state(p, IdealGas{}, 17);
  FlowPhysics<3> ph;
  ph.mu = 0.05;
  ph.prandtl = 0.7;
  for (FluxForm ff : {FluxForm::g_minus_fi, FluxForm::g}) {
    SemiDiscreteOperator<3> op(
        p, testing::unit_box<3>(true), Boundary<3>{},
        first_order(RiemannSolver::hllc, ff, LowMachFix::thornber, AreaForm::antisymmetric), ph);
    const Comparison r = compare(op);
    std::printf("steady P vs FD 3D periodic viscous %s: %.2e\n", to_string(ff).c_str(),
                r.worst_abs);
    INFO(to_string(ff) << ": max |FD - P| / max|J| " << r.worst_abs << " at (" << r.worst_row
                       << ", " << r.worst_col << ") fd " << r.worst_fd << " P " << r.worst_p);
    CHECK(r.worst_abs < tolerance);
    CHECK(r.outside == 0);
  }
}

TEST_CASE("local time steps: positive, and their minimum is the stable step", "[steady]") {
  for (CloudKind kind : {CloudKind::cavity, CloudKind::periodic})
    for (bool viscous : {false, true}) {
      const Cloud2 cl = make_cloud(kind);
      SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b, SchemeSettings{}, physics2(viscous));
      const auto y = op.initial_state();
      std::vector<Real> dtau(y.size(), -1.0);
      op.local_time_steps(y.data(), dtau.data());
      Real lo = std::numeric_limits<Real>::infinity();
      for (Index i = 0; i < op.particles(); ++i)
        for (int v = 0; v < 4; ++v) {
          CHECK(dtau[4 * i + v] > 0);
          CHECK(dtau[4 * i + v] == dtau[4 * i]);
          lo = std::min(lo, dtau[4 * i + v]);
        }
      const Real expect =
          std::min(op.advective_stable_dt(y.data()), op.viscous_stable_dt(y.data()));
      CHECK(lo == expect);
      op.set_diffusion_treatment(DiffusionTreatment::explicit_);
      CHECK(lo == op.explicit_stable_dt(0.0, y.data()));
      // viscosity large enough to make the viscous limit the smaller one in some particles
      if (viscous) {
        FlowPhysics<2> ph = physics2(true);
        ph.mu = 2.0;
        SemiDiscreteOperator<2> op2(cl.p, cl.box, cl.b, SchemeSettings{}, ph);
        op2.local_time_steps(y.data(), dtau.data());
        Real lo2 = std::numeric_limits<Real>::infinity();
        for (Real d : dtau) lo2 = std::min(lo2, d);
        CHECK(lo2 == op2.viscous_stable_dt(y.data()));
        CHECK(lo2 < op2.advective_stable_dt(y.data()));
      }
    }
}

TEST_CASE("project_update keeps the total mass of a closed domain", "[steady]") {
  // The mass change leaves as a uniform relative change of the state (fixed velocity and
  // temperature): dy -= eps y with sum of the mass entries 0.
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<Real> U(-1, 1);
  for (CloudKind kind : {CloudKind::cavity, CloudKind::periodic, CloudKind::open}) {
    const Cloud2 cl = make_cloud(kind);
    SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b, SchemeSettings{}, physics2(false));
    CHECK(op.residual_components() == 4);
    CHECK(op.closed_domain() == (kind != CloudKind::open));
    const auto y = op.initial_state();
    std::vector<Real> dy(op.size());
    for (Real& d : dy) d = U(gen) + 0.3;  // a nonzero mean
    const std::vector<Real> before = dy;
    op.project_update(y.data(), dy.data());
    Real sum = 0, mag = 0, sum0 = 0, mass = 0;
    for (Index i = 0; i < op.particles(); ++i) {
      sum += dy[4 * i];
      sum0 += before[4 * i];
      mass += y[4 * i];
      mag += std::abs(before[4 * i]);
    }
    if (kind == CloudKind::open) {
      CHECK(dy == before);
    } else {
      INFO(name(kind) << ": sum of the projected mass updates " << sum << " against " << mag);
      CHECK(std::abs(sum) < 1e-14 * mag);
      const Real eps = sum0 / mass;
      for (std::size_t k = 0; k < dy.size(); ++k) CHECK(dy[k] == Approx(before[k] - eps * y[k]));
    }
  }
}

TEST_CASE("moving clouds have no steady Jacobian", "[steady]") {
  const Cloud2 cl = make_cloud(CloudKind::periodic);
  SchemeSettings s;
  s.transport = Transport::lagrangian;
  SemiDiscreteOperator<2> op(cl.p, cl.box, cl.b, s, physics2(false));
  CHECK_FALSE(op.has_steady_jacobian());
  const auto y = op.initial_state();
  std::vector<Real> d(y.size());
  CsrMatrix J;
  CHECK_THROWS_AS(op.steady_jacobian_pattern(), Error);
  CHECK_THROWS_AS(op.steady_jacobian(y.data(), J), Error);
  CHECK_THROWS_AS(op.local_time_steps(y.data(), d.data()), Error);
  CHECK_THROWS_AS(op.project_update(y.data(), d.data()), Error);
}
