// Linear algebra of the implicit (viscous) part, per cloud size (issue 4, docs/performance.md):
// nonzeros per row, KLU (AMD) fill, analysis, factorisation and solve times of
//   - the exact two-ring 4x4-block Jacobian, I - gamma J          (linear_solver = direct), and
//   - the scalar one-ring diffusion preconditioner S = D - gamma K  (preconditioner = diffusion),
//     by KLU and by CHOLMOD's simplicial and supernodal factorisations (the BLAS CHOLMOD loads:
//     OpenBLAS where installed; LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/blas pins the
//     reference one),
// with the cost of one f_E and one f_I evaluation as the unit the linear algebra competes with.
// Periodic 2D lattice with a Taylor-Green state, Re = 1 on the unit box, Mach 0.1, gamma =
// 0.4359 dt_adv (ARK324's diagonal coefficient times the advective step). One thread; times are
// process CPU seconds per call (analysis and the exact Jacobian's assembly: wall clock, once).
// Usage: bench_implicit [max_particles=100000] [max_direct=10000] [max_klu_preconditioner=20000]
//                       [first_particles=1000] [size_factor=10]
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/timer.hpp"
#include "linalg/sparse_cholesky.hpp"
#include "linalg/sparse_lu.hpp"
#include "particles/generators.hpp"
#include "semidiscrete/operator.hpp"

using namespace mlsale;

namespace {

// Process CPU seconds per call (one thread: the figure that holds on a shared machine, where
// the wall clock also measures the other jobs).
template <class F>
double seconds_per_call(F&& f, double min_seconds = 0.5) {
  f();  // warm up
  int reps = 0;
  const double c0 = cpu_seconds();
  do {
    f();
    ++reps;
  } while (cpu_seconds() - c0 < min_seconds);
  return (cpu_seconds() - c0) / reps;
}

}  // namespace

int main(int argc, char** argv) {
  const Index max_n = argc > 1 ? std::atol(argv[1]) : 100000;
  const Index max_direct = argc > 2 ? std::atol(argv[2]) : 10000;
  const Index max_klu_prec = argc > 3 ? std::atol(argv[3]) : 20000;
  const Index first_n = argc > 4 ? std::atol(argv[4]) : 1000;
  const Index size_factor = argc > 5 ? std::max(2L, std::atol(argv[5])) : 10;
  omp_set_num_threads(1);
  using Model = Euler<2>;
  IdealGas gas;
  const Real mach = 0.1, re = 1.0;
  std::printf("%9s %8s %6s %9s %8s %7s %10s %10s %10s %10s\n", "particles", "matrix", "nnz/row",
              "nnz", "fill", "assem_s", "analyse_s", "factor_s", "solve_s", "f_I_s");
  for (Index n = first_n; n <= max_n; n *= size_factor) {
    const Index side = static_cast<Index>(std::llround(std::sqrt(static_cast<double>(n))));
    LatticeSpec<2> spec;
    spec.box.periodic = {true, true};
    spec.n = {side, side};
    spec.h_over_dx = 1.3;
    auto p = make_lattice(spec);
    const Real c = 1.0 / mach, pres = c * c / gas.gamma;
    for (Index i = 0; i < p.size(); ++i) {
      const Real x = 2 * M_PI * p.x(0, i), y = 2 * M_PI * p.x(1, i);
      p.U.col(i) = Model::to_conserved(
          Model::primitive(1.0, Vec<2>(std::sin(x) * std::cos(y), -std::cos(x) * std::sin(y)),
                           pres),
          gas);
    }
    FlowPhysics<2> phys{gas};
    phys.mu = 1.0 / re;
    SchemeSettings s;
    SemiDiscreteOperator<2> op(p, spec.box, Boundary<2>{}, s, phys);
    auto y = op.initial_state();
    std::vector<Real> f(y.size()), z(y.size());
    const Real gamma = 0.4359 * op.advective_stable_dt(y.data());
    const double t_fe = seconds_per_call([&] { op.rhs_explicit(0, y.data(), f.data()); });
    const double t_fi = seconds_per_call([&] { op.rhs_implicit(0, y.data(), f.data()); });
    const Index np = p.size();
    std::printf("%9ld %8s %38s f_E %.3e s, f_I %.3e s, gamma %.3e\n", static_cast<long>(np),
                "(units)", "", t_fe, t_fi, gamma);

    // Diffusion preconditioner: a setup assembles S and factors it; separate factorisations
    // of the same S time KLU and CHOLMOD alone.
    op.preconditioner_setup(0, y.data(), gamma);
    const CsrMatrix& S = op.preconditioner_matrix();
    if (np <= max_klu_prec) {
      SparseLu probe;
      probe.factor(S);
      const double t_factor = seconds_per_call([&] { probe.factor(S); });
      std::vector<Real> rhs(3 * np);
      for (Index i = 0; i < 3 * np; ++i) rhs[i] = f[i % f.size()];
      const double t_solve = seconds_per_call([&] {
        std::vector<Real> b = rhs;
        probe.solve(b.data(), 3);
      });
      std::printf("%9ld %8s %6.1f %9ld %8.2f %7s %10.3e %10.3e %10.3e %10.3e\n",
                  static_cast<long>(np), "diff-klu", static_cast<double>(S.nnz()) / np,
                  static_cast<long>(S.nnz()), static_cast<double>(probe.lu_nnz()) / S.nnz(), "-",
                  probe.analyse_seconds(), t_factor, t_solve, t_fi);
    }
    // The same S by CHOLMOD, simplicial and supernodal (S is symmetric positive definite by
    // construction), and the largest difference of their solves relative to the solution.
    std::vector<Real> rhs(3 * np), x_simplicial;
    for (Index i = 0; i < 3 * np; ++i) rhs[i] = f[i % f.size()];
    for (auto kind : {CholeskyKind::simplicial, CholeskyKind::supernodal}) {
      SparseCholesky chol(kind);
      chol.factor(S);
      const double t_cfactor = seconds_per_call([&] { chol.factor(S); });
      const double t_csolve = seconds_per_call([&] {
        std::vector<Real> b = rhs;
        chol.solve(b.data(), 3);
      });
      std::vector<Real> x = rhs;
      chol.solve(x.data(), 3);
      Real diff = 0, scale = 0;
      if (kind == CholeskyKind::simplicial) x_simplicial = x;
      for (Index k = 0; k < 3 * np; ++k) {
        diff = std::max(diff, std::abs(x[k] - x_simplicial[k]));
        scale = std::max(scale, std::abs(x_simplicial[k]));
      }
      std::printf("%9ld %8s %6.1f %9ld %8.2f %7s %10.3e %10.3e %10.3e %10.3e  solve diff %.1e\n",
                  static_cast<long>(np), chol.supernodal() ? "chol-sup" : "chol-smp",
                  static_cast<double>(S.nnz()) / np, static_cast<long>(S.nnz()),
                  static_cast<double>(chol.factor_nnz()) / S.nnz(), "-", chol.analyse_seconds(),
                  t_cfactor, t_csolve, t_fi, diff / scale);
      std::fflush(stdout);
    }

    if (np > max_direct) continue;
    CsrMatrix J = op.jacobian_pattern();
    Timer tj;
    op.jacobian_implicit(0, y.data(), J);
    const double t_jac = tj.seconds();
    CsrMatrix M = J;
    for (Index i = 0; i < M.rows; ++i)
      for (Index k = M.row_ptr[i]; k < M.row_ptr[i + 1]; ++k)
        M.val[k] = (M.col[k] == i ? 1.0 : 0.0) - gamma * J.val[k];
    SparseLu dlu;
    Timer tf;
    dlu.factor(M);
    const double t_first = tf.seconds();
    const double t_dfactor = t_first - dlu.analyse_seconds();
    const double t_dsolve = seconds_per_call([&] {
      z = f;
      dlu.solve(z.data(), 1);
    });
    std::printf("%9ld %8s %6.1f %9ld %8.2f %7.3f %10.3e %10.3e %10.3e %10.3e\n",
                static_cast<long>(np), "jacobian", static_cast<double>(M.nnz()) / M.rows,
                static_cast<long>(M.nnz()), static_cast<double>(dlu.lu_nnz()) / M.nnz(), t_jac,
                dlu.analyse_seconds(), t_dfactor, t_dsolve, t_fi);
    std::fflush(stdout);
  }
  return 0;
}
