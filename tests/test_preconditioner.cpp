// The sparse LU wrapper and the diffusion preconditioner of the viscous operator: KLU solves
// against a dense solve, refactorisation and singular matrices; the preconditioner matrix is a
// consistent Laplacian, its solve is the inverse it claims, it stays close to I - gamma J on
// walled clouds, and GMRES with it integrates Taylor-Green without assembling any Jacobian.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "core/errors.hpp"
#include "linalg/sparse_cholesky.hpp"
#include "linalg/sparse_lu.hpp"
#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"
#include "time/integrator.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

// What a default IntegratorSettings was before its defaults became the declared keys' (method
// auto, order 0 = 3, cfl 0.5): these tests were written against explicit, order 4, cfl 1.
IntegratorSettings base_settings() {
  IntegratorSettings s;
  s.method = IntegratorMethod::explicit_;
  s.order = 4;
  s.cfl_safety = 1;
  return s;
}

CsrMatrix from_dense(const Eigen::MatrixXd& M) {
  CsrMatrix A;
  A.rows = M.rows();
  A.cols = M.cols();
  A.row_ptr.push_back(0);
  for (Index i = 0; i < A.rows; ++i) {
    for (Index j = 0; j < A.cols; ++j)
      if (M(i, j) != 0 || i == j) {
        A.col.push_back(j);
        A.val.push_back(M(i, j));
      }
    A.row_ptr.push_back(static_cast<Index>(A.col.size()));
  }
  return A;
}

Eigen::MatrixXd to_dense(const CsrMatrix& A) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(A.rows, A.cols);
  for (Index i = 0; i < A.rows; ++i)
    for (Index k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k) M(i, A.col[k]) = A.val[k];
  return M;
}

// Taylor-Green-like state with uniform density and pressure (Mach 0.1 for unit velocity).
void set_state(ParticleSet<2>& p, const IdealGas& gas, bool shear_only) {
  const Real pres = 100.0 / gas.gamma;
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = 2 * M_PI * p.x(0, i), y = 2 * M_PI * p.x(1, i);
    const Vec<2> u = shear_only ? Vec<2>(0.0, std::sin(x))
                                : Vec<2>(std::sin(x) * std::cos(y), -std::cos(x) * std::sin(y));
    p.U.col(i) = Model::to_conserved(Model::primitive(1.0, u, pres), gas);
  }
}

FlowPhysics<2> physics(Real mu) {
  FlowPhysics<2> ph;
  ph.mu = mu;
  return ph;
}

}  // namespace

TEST_CASE("SparseLu: solves, refactors, several right-hand sides, singular matrices", "[linalg]") {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<Real> U(-1, 1);
  const Index n = 30;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    M(i, i) = 4 + U(gen);
    M(i, (i + 1) % n) = U(gen);
    M(i, (i + 7) % n) = U(gen);
    M((i + 3) % n, i) = U(gen);
  }
  CsrMatrix A = from_dense(M);
  SparseLu lu;
  lu.factor(A);
  REQUIRE(lu.factored());
  CHECK(lu.lu_nnz() >= A.nnz() / 2);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
  Eigen::MatrixXd X = B;
  lu.solve(X.data(), 3);
  CHECK((M * X - B).norm() < 1e-12 * B.norm());

  // Same pattern, new values: refactor, and the solve follows the new matrix.
  Eigen::MatrixXd M2 = M;
  for (Index k = 0; k < A.nnz(); ++k) A.val[k] *= 1 + 0.3 * U(gen);
  M2 = to_dense(A);
  lu.factor(A);
  Eigen::VectorXd b = Eigen::VectorXd::Random(n), x = b;
  lu.solve(x.data());
  CHECK((M2 * x - b).norm() < 1e-12 * b.norm());

  // A zero row cannot be factored: a NumericalError that says so.
  Eigen::MatrixXd S = M;
  S.row(5).setZero();
  CsrMatrix As = from_dense(S);
  SparseLu lus;
  CHECK_THROWS_AS(lus.factor(As), NumericalError);
  CHECK_FALSE(lus.factored());
  CHECK_THROWS_AS(lus.solve(x.data()), Error);
}

TEST_CASE("SparseCholesky: solves SPD systems, refactors, refuses indefinite ones", "[linalg]") {
  const Index n = 40;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {  // periodic 1D Laplacian + mass: SPD
    M(i, i) = 2.5;
    M(i, (i + 1) % n) = M((i + 1) % n, i) = -1;
    M(i, (i + 5) % n) = M((i + 5) % n, i) = -0.2;
  }
  CsrMatrix A = from_dense(M);
  SparseCholesky ch;
  ch.factor(A);
  REQUIRE(ch.factored());
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3), X = B;
  ch.solve(X.data(), 3);
  CHECK((M * X - B).norm() < 1e-12 * B.norm());
  for (Index i = 0; i < n; ++i) M(i, i) += 0.5;  // same pattern, new values
  CsrMatrix A2 = from_dense(M);
  ch.factor(A2);
  X = B;
  ch.solve(X.data(), 3);
  CHECK((M * X - B).norm() < 1e-12 * B.norm());
  M(7, 7) = -3;  // indefinite
  CsrMatrix A3 = from_dense(M);
  CHECK_THROWS_AS(ch.factor(A3), NumericalError);
  CHECK_FALSE(ch.factored());
}

TEST_CASE("diffusion preconditioner: a consistent Laplacian, and its solve is D S^-1",
          "[viscous][preconditioner]") {
  const Index n = 24;
  auto p = testing::unit_cloud<2>(n, 0.0, true, 1.3);
  IdealGas gas;
  set_state(p, gas, true);
  const Real mu = 0.01;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                             physics(mu));
  REQUIRE(op.has_preconditioner());
  auto y = op.initial_state();
  const Real gamma = 1e-3;
  op.preconditioner_setup(0, y.data(), gamma);
  const CsrMatrix& S = op.preconditioner_matrix();
  REQUIRE(S.rows == p.size());
  // Pruned to the pairs within 1.8 spacings: on a lattice the 8 nearest neighbours of the ~20
  // in the MLS support (preconditioner.cpp), far below the 207 per row of J.
  CHECK(S.nnz() == 9 * S.rows);
  CHECK(op.counters().pattern_builds == 0);  // the Jacobian pattern was never built

  // (D - S)/gamma = K acting on u = m / (V rho) is V mu laplacian(u); for the shear wave
  // u_y = sin(2 pi x) that is -V mu (2 pi)^2 sin(2 pi x).
  const Index np = p.size();
  const Eigen::MatrixXd Sd = to_dense(S);
  Eigen::VectorXd u(np), mass(np), exact(np), f(np);
  for (Index i = 0; i < np; ++i) {
    mass[i] = y[i * 4];
    u[i] = y[i * 4 + 2] / mass[i];
    exact[i] = -p.volume[i] * mu * 4 * M_PI * M_PI * std::sin(2 * M_PI * p.x(0, i));
  }
  const Eigen::VectorXd Ku = (Eigen::MatrixXd(mass.asDiagonal()) - Sd) * u / gamma;
  const Real consistency = (Ku - exact).norm() / exact.norm();
  INFO("relative L2 error of K u against V mu laplacian(u): " << consistency);
  CHECK(consistency < 0.02);  // measured 5.7e-3 at 24^2 (6.3e-3 with the unpruned support)
  // and it is the stiff part of the real operator: rhs_implicit's momentum agrees as closely.
  std::vector<Real> fi(y.size());
  op.rhs_implicit(0, y.data(), fi.data());
  for (Index i = 0; i < np; ++i) f[i] = fi[i * 4 + 2];
  CHECK((Ku - f).norm() / f.norm() < 0.02);

  // z = P^{-1} r: mass rows pass through, the others are D S^{-1} r per variable.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<Real> U(-1, 1);
  std::vector<Real> r(y.size()), z(y.size());
  for (auto& v : r) v = U(gen);
  op.preconditioner_solve(r.data(), z.data());
  for (int v = 0; v < 4; ++v) {
    Eigen::VectorXd rv(np), zv(np);
    for (Index i = 0; i < np; ++i) {
      rv[i] = r[i * 4 + v];
      zv[i] = z[i * 4 + v];
    }
    if (v == 0) {
      CHECK(zv == rv);
    } else {
      const Eigen::VectorXd w = zv.cwiseQuotient(mass);
      CHECK((Sd * w - rv).norm() < 1e-11 * rv.norm());
    }
  }
}

// max over five momentum modes v of ||P^-1 (I - gamma J) v - v|| / ||v|| (preconditioned) and
// ||(I - gamma J) v - v|| / ||v|| (not); mode(kx, ky, phase, x, y) gives the two components.
template <class Mode>
std::pair<Real, Real> identity_deviation(SemiDiscreteOperator<2>& op, const ParticleSet<2>& p,
                                         const std::vector<Real>& y, Real gamma, std::uint64_t seed,
                                         Mode mode) {
  CsrMatrix J = op.jacobian_pattern();
  op.jacobian_implicit(0, y.data(), J);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(J.rows, J.cols) - gamma * to_dense(J);
  op.preconditioner_setup(0, y.data(), gamma);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<Real> U(-1, 1);
  Real worst = 0, worst_unpreconditioned = 0;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(J.rows);
    const Real kx = 1 + trial, ky = 2 + trial % 2, ph = 3 * U(gen);
    for (Index i = 0; i < p.size(); ++i) {
      const Vec<2> m = mode(kx, ky, ph, p.x(0, i), p.x(1, i));
      v[i * 4 + 1] = m[0];
      v[i * 4 + 2] = m[1];
    }
    v *= y[0];  // momentum scale
    const Eigen::VectorXd Av = A * v;
    Eigen::VectorXd w(J.rows);
    op.preconditioner_solve(Av.data(), w.data());
    worst = std::max(worst, (w - v).norm() / v.norm());
    worst_unpreconditioned = std::max(worst_unpreconditioned, (Av - v).norm() / v.norm());
  }
  return {worst, worst_unpreconditioned};
}

TEST_CASE("diffusion preconditioner stays close to I - gamma J with no-slip walls",
          "[viscous][preconditioner]") {
  // For momentum vectors v, ||P^{-1}(I - gamma J) v - v|| / ||v|| measures how far the
  // preconditioned operator is from the identity at a step where gamma mu / dx^2 = 10 (the
  // regime IMEX exists for). Measured: 0.69, pruned or not (35.6 unpreconditioned); 4.3 with the
  // wall penalty left out of P, so the bound below fails without it.
  const Index n = 16;
  auto p = testing::unit_cloud<2>(n, 0.0, false, 1.3);
  IdealGas gas;
  set_state(p, gas, false);
  std::array<BoundaryCondition<2>, 4> sides{};
  const Real T0 = 100.0 / gas.gamma / (gas.gamma - 1) / gas.cv();  // e / c_v of the state
  for (auto& b : sides) {
    b.type = BoundaryType::no_slip_wall;
    b.temperature = T0;  // isothermal
  }
  const Box<2> box = testing::unit_box<2>(false);
  const auto b = make_box_boundary(box, 1.0 / n, p.h[0], sides);
  const Real mu = 0.01;
  SemiDiscreteOperator<2> op(p, box, b, SchemeSettings{}, physics(mu));
  auto y = op.initial_state();
  const Real dx = 1.0 / n;
  const Real gamma = 10 * dx * dx / mu * y[0] / p.volume[0];
  const auto [worst, worst_unpreconditioned] =
      identity_deviation(op, p, y, gamma, 9, [](Real kx, Real ky, Real ph, Real x, Real yy) {
        return Vec<2>(std::sin(M_PI * kx * x + ph) * std::sin(M_PI * ky * yy),
                      std::cos(M_PI * ky * x) * std::sin(M_PI * kx * yy + ph));
      });
  INFO("||P^-1 A v - v|| / ||v||: " << worst << "; unpreconditioned ||A v - v|| / ||v||: "
                                    << worst_unpreconditioned);
  CHECK(worst_unpreconditioned > 5);
  CHECK(worst < 1.0);
}

TEST_CASE("pruned diffusion preconditioner on a jittered cloud: SPD, sparse, close to I - gamma J",
          "[viscous][preconditioner]") {
  // Jitter 0.3 moves pairs across the pruning radius, so rows keep different numbers of pairs
  // and different scalings; S must stay symmetric positive definite (Cholesky) and P^-1 A near
  // the identity. Measured: 9.7 nnz per row, ||P^-1 A v - v|| / ||v|| = 0.57 (38.8 without P).
  const Index n = 16;
  auto p = testing::unit_cloud<2>(n, 0.3, true, 1.3);
  IdealGas gas;
  set_state(p, gas, false);
  const Real mu = 0.01;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                             physics(mu));
  auto y = op.initial_state();
  const Real dx = 1.0 / n;
  const Real gamma = 10 * dx * dx / mu * y[0] / p.volume[0];
  op.preconditioner_setup(0, y.data(), gamma);
  CHECK(std::string(op.preconditioner_factorisation()) == "Cholesky (CHOLMOD)");
  const CsrMatrix& S = op.preconditioner_matrix();
  const Eigen::MatrixXd Sd = to_dense(S);
  CHECK((Sd - Sd.transpose()).norm() <= 1e-13 * Sd.norm());
  INFO("nnz per row " << double(S.nnz()) / S.rows);
  CHECK(S.nnz() < 14 * S.rows);
  const auto [worst, worst_unpreconditioned] =
      identity_deviation(op, p, y, gamma, 3, [](Real kx, Real ky, Real ph, Real x, Real yy) {
        return Vec<2>(std::sin(2 * M_PI * kx * x + ph) * std::cos(2 * M_PI * ky * yy),
                      std::cos(2 * M_PI * ky * x) * std::sin(2 * M_PI * kx * yy + ph));
      });
  INFO("||P^-1 A v - v|| / ||v||: " << worst << "; unpreconditioned " << worst_unpreconditioned);
  CHECK(worst_unpreconditioned > 5);
  CHECK(worst < 1.0);
}

TEST_CASE("GMRES with the diffusion preconditioner: no Jacobian, few iterations, same answer",
          "[viscous][preconditioner][integrator]") {
  const Index n = 16;
  IdealGas gas;
  const Real mu = 1.0;  // Re = 1: the viscous limit is 18x below the acoustic one here
  auto run = [&](IntegratorMethod method, LinearSolverKind solver, IntegratorStats& st,
                 OperatorCounters& oc) {
    auto p = testing::unit_cloud<2>(n, 0.0, true, 1.3);
    set_state(p, gas, false);
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                               physics(mu));
    op.set_diffusion_treatment(method == IntegratorMethod::imex ? DiffusionTreatment::implicit
                                                                : DiffusionTreatment::explicit_);
    IntegratorSettings s = base_settings();
    s.method = method;
    s.order = 3;
    s.linear_solver = solver;
    Integrator integ(op, 0.0, op.initial_state(), s);
    integ.advance_to(0.05);
    st = integ.stats();
    oc = op.counters();
    return op.particles_of(integ.state().data());
  };
  IntegratorStats se, sg;
  OperatorCounters ce, cg;
  const auto pe = run(IntegratorMethod::explicit_, LinearSolverKind::automatic, se, ce);
  const auto pg = run(IntegratorMethod::imex, LinearSolverKind::gmres, sg, cg);
  INFO("gmres: steps " << sg.steps << " newton " << sg.newton_iters << " linear " << sg.linear_iters
                       << " setups " << sg.linear_setups << "; explicit steps " << se.steps);
  CHECK(cg.jacobian_evals == 0);
  CHECK(cg.pattern_builds == 0);
  CHECK(sg.jacobian_nnz == 0);
  CHECK(sg.linear_setups > 0);
  CHECK(sg.linear_iters <= 4 * sg.newton_iters);  // measured 2.3 per Newton iteration
  // At rtol 1e-6 the IMEX step is set by accuracy, not by the viscous limit (measured 63
  // against 106 explicit steps).
  CHECK(sg.steps < se.steps);
  // Both integrate the same semi-discretisation to the tolerance: their velocities agree far
  // below the spatial error of this cloud (5e-3).
  Real diff = 0, norm = 0;
  for (Index i = 0; i < pe.size(); ++i) {
    for (int d = 1; d <= 2; ++d) {
      diff += std::pow(pe.U(d, i) - pg.U(d, i), 2);
      norm += std::pow(pe.U(d, i), 2);
    }
  }
  CHECK(std::sqrt(diff / norm) < 1e-4);
}

TEST_CASE("linear_solver = auto: GMRES on a 2D periodic cloud, KLU on a walled strip",
          "[viscous][preconditioner][integrator]") {
  IdealGas gas;
  IntegratorSettings s = base_settings();
  s.method = IntegratorMethod::imex;
  {
    auto p = testing::unit_cloud<2>(16, 0.0, true, 1.3);
    set_state(p, gas, false);
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                               physics(1.0));
    Integrator integ(op, 0.0, op.initial_state(), s);
    INFO(integ.describe());
    CHECK_THAT(integ.describe(), Catch::Contains("linear_solver=gmres"));
    CHECK_THAT(integ.describe(), Catch::Contains("prec=diffusion"));
  }
  {
    // 24 x 4 strip between no-slip walls (a Couette channel): small factors, direct.
    LatticeSpec<2> spec;
    spec.box.hi = {6.0, 1.0};
    spec.box.periodic = {true, false};
    spec.n = {24, 4};
    spec.h_over_dx = 1.3;
    auto p = make_lattice(spec);
    set_state(p, gas, true);
    std::array<BoundaryCondition<2>, 4> sides{};
    for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
    const auto b = make_box_boundary(spec.box, 0.25, p.h[0], sides);
    SemiDiscreteOperator<2> op(p, spec.box, b, SchemeSettings{}, physics(1.0));
    Integrator integ(op, 0.0, op.initial_state(), s);
    INFO(integ.describe());
    CHECK_THAT(integ.describe(), Catch::Contains("linear_solver=direct"));
  }
}

TEST_CASE("estimated KLU fill of the Jacobian from the scalar two-ring graph",
          "[viscous][linalg]") {
  // linear_solver = auto decides on AMD's nnz(L + U) of the Jacobian; the operator estimates it
  // from the scalar graph (nvar^2 times smaller). It must agree with the analysis of the full
  // block pattern, on periodic squares and on walled strips. Measured: within 0.6 % on the
  // squares, 0.8 % on the 40-across strip, 9 % on the 10-across one (60 particles, where AMD's
  // tie-breaking differs). The decision needs about 10 %: the cases of docs/viscous.md sit
  // at least that far from the threshold of 250 per row, except the 16^2 cavity (276), where
  // both solvers take the same time.
  IdealGas gas;
  auto compare = [&](SemiDiscreteOperator<2>& op, const char* what) {
    const double fast = op.estimated_direct_lu_nnz();  // before the pattern exists
    SparseLu full;
    full.analyse(op.jacobian_pattern());
    const double exact = full.estimated_lu_nnz();
    INFO(what << ": scalar-graph estimate " << fast << ", full analysis " << exact);
    CHECK(std::abs(fast / exact - 1) < 0.1);
  };
  for (Index n : {8, 16, 24}) {
    auto p = testing::unit_cloud<2>(n, 0.0, true, 1.3);
    set_state(p, gas, false);
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                               physics(1.0));
    compare(op, "periodic square");
  }
  for (Index n : {10, 40}) {
    auto c = testing::channel_strip(n);
    set_state(c.particles, gas, true);
    SemiDiscreteOperator<2> op(c.particles, c.spec.box, c.walls, SchemeSettings{}, physics(1.0));
    compare(op, "walled strip");
  }
}
