// The unifying claim of the paper (§5), executable: each preset of the one operator gives the
// semi-discrete right-hand side of its method exactly as the paper writes it.
//
// For every preset this file holds an independent, deliberately plain implementation of that
// method's d(V_i U_i)/dt for the Euler equations on a periodic cloud: brute-force O(N^2) pair
// loops over all particles with their own minimum image, their own kernel gradients, Shepard
// functions and renormalisation matrices. It reuses only Kernel values, the Riemann solvers
// (numerical_flux: "G_ij of the same Riemann solver"), the Euler flux and, for the two MLS
// presets, the library's MLS shape functions; never the operator, the geometry or the areas.
//
//   mls-sph-ale  Eq. 15 with A_ij = V_i grad N_ji - V_j grad N_ij (Eq. 81), Eq. 16, Eq. 20
//   fvpm         Eq. 73, A_ij from Eq. 78 by one-point quadrature (Eq. 81), Shepard psi (Eq. 66)
//   sph-ale      Eq. 82: -V_i sum_j V_j (F_i + F_j) grad_i W_ij, with a Riemann solver
//                -2 V_i sum_j V_j G_ij grad_i W_ij; Vila's volume equation
//   gizmo-mfv    Eq. 91 with psi~_j(x_i) = (B_V)_i grad_i W_ij V_j (Eq. 102), B_V from Eq. 99
//   fpm          Eq. 113: dU_i/dt = -2 sum_j grad N_ji . (G_ij - F_i), MLS, fixed volumes
//
// Exact reductions agree to 1e-12 relative (max |difference| / max |value|) on a jittered
// (0.3) periodic 10 x 10 cloud with non-uniform volumes and a smooth random-ish state. The
// reductions that hold only under a condition are checked under it and their difference off
// it is measured and asserted (the numbers are printed; docs/schemes.md quotes them):
//   Eq. 115      FPM = MLS-SPH-ALE (Eulerian, fixed volumes) on a uniform lattice
//   Eq. 116-117  ... on any cloud once grad N_ji is replaced by V_j grad_i W_ij
//   Eq. 84-85    SPH-ALE / Gizmo-MFV areas approximate the MLS ones
//   Eq. 86/82    the self-contribution F_i drops out of the kernel form on a lattice only
//   Eq. 100      Hopkins' B_H form (Eq. 89-90) equals the B_V form (Eq. 102) only when
//                V_j grad_i W_ij is proportional to psi_j(x_i): Gaussian kernel, equal volumes
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "approx/mls.hpp"
#include "neighbors/neighbor_list.hpp"
#include "riemann/riemann.hpp"
#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;
using State = Model::State;
using V2 = Vec<2>;

namespace {

const IdealGas gas(1.4);

// ---- cloud and state ------------------------------------------------------------------------

struct CloudSpec {
  Index n = 10;
  Real jitter = 0.3;
  bool vary_volumes = true;  // V_i = dx^2 (1 + 0.2 xi_i): the algebra must not need V_i = V_j
  KernelType kernel = KernelType::wendland_c4;
  Real h_over_dx = 1.3;
  std::uint64_t seed = 11;
};

// Smooth random-ish state: each primitive variable is a constant plus modes (kx, ky) in
// {0, 1, 2}^2 with random amplitudes and phases.
ParticleSet<2> make_cloud(const CloudSpec& c) {
  ParticleSet<2> p = testing::unit_cloud<2>(c.n, c.jitter, true, c.h_over_dx, c.seed);
  std::mt19937_64 gen(c.seed + 1000);
  std::uniform_real_distribution<Real> uni(-1.0, 1.0);
  if (c.vary_volumes)
    for (Index i = 0; i < p.size(); ++i) p.volume[i] *= 1 + 0.2 * uni(gen);
  const Real base[4] = {1.0, 0.3, -0.2, 1.0}, amp[4] = {0.1, 0.1, 0.1, 0.08};
  Real a[4][3][3], phi[4][3][3];
  for (int v = 0; v < 4; ++v)
    for (int kx = 0; kx < 3; ++kx)
      for (int ky = 0; ky < 3; ++ky) {
        a[v][kx][ky] = amp[v] * uni(gen);
        phi[v][kx][ky] = M_PI * uni(gen);
      }
  for (Index i = 0; i < p.size(); ++i) {
    Real q[4];
    for (int v = 0; v < 4; ++v) {
      q[v] = base[v];
      for (int kx = 0; kx < 3; ++kx)
        for (int ky = 0; ky < 3; ++ky)
          q[v] += a[v][kx][ky] *
                  std::cos(2 * M_PI * (kx * p.x(0, i) + ky * p.x(1, i)) + phi[v][kx][ky]);
    }
    p.U.col(i) = Model::to_conserved(Model::primitive(q[0], V2(q[1], q[2]), q[3]), gas);
  }
  return p;
}

// ---- result of a right-hand side: d(V U)/dt, and dx/dt, dV/dt for moving clouds ------------

struct Rhs {
  Eigen::Matrix<Real, 4, Eigen::Dynamic> dVU;
  Eigen::Matrix<Real, 2, Eigen::Dynamic> dx;
  Eigen::VectorXd dV;
  bool moving = false;
};

Rhs operator_rhs(const ParticleSet<2>& p, const SchemeSettings& s) {
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  const Index n = p.size();
  Rhs r;
  r.moving = op.moving();
  r.dVU.resize(4, n);
  for (Index i = 0; i < n; ++i)
    for (int v = 0; v < 4; ++v) r.dVU(v, i) = f[i * 4 + v];
  if (r.moving) {
    r.dx.resize(2, n);
    r.dV.resize(n);
    for (Index i = 0; i < n; ++i) {
      for (int a = 0; a < 2; ++a) r.dx(a, i) = f[4 * n + 2 * i + a];
      r.dV[i] = f[6 * n + i];
    }
  }
  return r;
}

// max |a - b| / max |b|
template <class A, class B>
Real rel_diff(const A& a, const B& b) {
  const Real scale = b.cwiseAbs().maxCoeff();
  return (a - b).cwiseAbs().maxCoeff() / (scale > 0 ? scale : 1.0);
}

Real rel_diff(const Rhs& a, const Rhs& b) {
  Real d = rel_diff(a.dVU, b.dVU);
  if (a.moving && b.moving) {
    d = std::max(d, rel_diff(a.dV, b.dV));
    d = std::max(d, rel_diff(a.dx, b.dx));
  }
  return d;
}

// ---- the plain building blocks ---------------------------------------------------------------

// Minimum image in the unit periodic box: x_j - x_i.
V2 disp(const ParticleSet<2>& p, Index i, Index j) {
  V2 d = p.x.col(j) - p.x.col(i);
  for (int a = 0; a < 2; ++a) d[a] -= std::round(d[a]);
  return d;
}

// grad_i W_ij = grad_x W(|x - x_j|, h) at x = x_i = W'(r) (x_i - x_j) / r
V2 grad_W(const Kernel& W, const ParticleSet<2>& p, Index i, Index j) {
  const V2 d = disp(p, i, j);
  const Real r = d.norm(), h = p.h[i];
  if (r == 0 || r >= W.kappa() * h) return V2::Zero();
  return W.derivative(r, h) * (-d) / r;
}

Real W_ij(const Kernel& W, const ParticleSet<2>& p, Index i, Index j) {
  const Real r = disp(p, i, j).norm();
  return r < W.kappa() * p.h[i] ? W.value(r, p.h[i]) : 0.0;
}

// Dense N x N table of vectors: g[i * n + j].
using Table = std::vector<V2>;

// Shepard functions (Eq. 66) and their exact gradient (Eq. 75) at x_i:
// grad psi_j(x_i) = grad W_j(x_i) / sigma_i - psi_j(x_i) grad sigma_i / sigma_i.
Table shepard_gradients(const Kernel& W, const ParticleSet<2>& p) {
  const Index n = p.size();
  Table g(static_cast<std::size_t>(n * n), V2::Zero());
  for (Index i = 0; i < n; ++i) {
    Real sigma = 0;
    V2 dsigma = V2::Zero();
    for (Index k = 0; k < n; ++k) {
      sigma += W_ij(W, p, i, k);
      dsigma += grad_W(W, p, i, k);
    }
    for (Index j = 0; j < n; ++j)
      g[i * n + j] = grad_W(W, p, i, j) / sigma - (W_ij(W, p, i, j) / sigma) * dsigma / sigma;
  }
  return g;
}

// Kernel-gradient approximation of grad N_ji (Eq. 84): V_j grad_i W_ij.
Table kernel_gradients(const Kernel& W, const ParticleSet<2>& p) {
  const Index n = p.size();
  Table g(static_cast<std::size_t>(n * n), V2::Zero());
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) g[i * n + j] = p.volume[j] * grad_W(W, p, i, j);
  return g;
}

Mat<2> inverse2(const Mat<2>& m) {
  const Real det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  Mat<2> r;
  r << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
  return r / det;
}

// Eq. 102: psi~_j(x_i) = (B_V)_i grad_i W_ij V_j, with Eq. 99:
// delta^{a g} = sum_j B^{a b} d_b W_ij (x_j - x_i)^g V_j, i.e. B_V = C^{-1},
// C = sum_j (grad_i W_ij V_j) (x_j - x_i)^T.
Table gizmo_gradients_BV(const Kernel& W, const ParticleSet<2>& p) {
  const Index n = p.size();
  Table g = kernel_gradients(W, p);
  for (Index i = 0; i < n; ++i) {
    Mat<2> C = Mat<2>::Zero();
    for (Index j = 0; j < n; ++j) C += g[i * n + j] * disp(p, i, j).transpose();
    const Mat<2> B = inverse2(C);
    for (Index j = 0; j < n; ++j) g[i * n + j] = B * g[i * n + j];
  }
  return g;
}

// Hopkins' own form, Eq. 89-90: psi~_j(x_i) = (B_H)_i (x_j - x_i) psi_j(x_i),
// delta = sum_j B_H (x_j - x_i)(x_j - x_i)^T psi_j(x_i), psi_j(x_i) = W_ij / sum_k W_ik.
Table gizmo_gradients_BH(const Kernel& W, const ParticleSet<2>& p) {
  const Index n = p.size();
  Table g(static_cast<std::size_t>(n * n), V2::Zero());
  for (Index i = 0; i < n; ++i) {
    Real omega = 0;
    for (Index k = 0; k < n; ++k) omega += W_ij(W, p, i, k);
    Mat<2> E = Mat<2>::Zero();
    for (Index j = 0; j < n; ++j) {
      const V2 d = disp(p, i, j);
      E += d * d.transpose() * (W_ij(W, p, i, j) / omega);
    }
    const Mat<2> B = inverse2(E);
    for (Index j = 0; j < n; ++j) g[i * n + j] = B * disp(p, i, j) * (W_ij(W, p, i, j) / omega);
  }
  return g;
}

// The library's MLS shape functions (allowed for the MLS presets), copied into a dense table.
Table mls_gradients(const Kernel& W, const ParticleSet<2>& p, int degree) {
  const Index n = p.size();
  NeighborList<2> nl;
  nl.build(testing::unit_box<2>(true), p.x, p.h, W.kappa(), 0.0);
  ApproxSettings a;
  a.kernel = W.type();
  a.degree = degree;
  a.gradient = GradientStrategy::mls;
  ShapeFunctions<2> sf;
  compute_shape_functions<2>(p.x, p.volume, p.h, nl, W, a, sf);
  Table g(static_cast<std::size_t>(n * n), V2::Zero());
  for (Index i = 0; i < n; ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k) g[i * n + nl.neighbor(k)] = sf.grad.col(k);
  return g;
}

V2 velocity(const ParticleSet<2>& p, Index i) {
  return Model::to_primitive(State(p.U.col(i)), gas).segment<2>(1);
}

// G(U_i, U_j) . A = |A| G(U_i, U_j, A / |A|, w): the Riemann problem is posed along the area
// vector (the direction the paper's G_ij . A_ij projects on).
State flux_dot(RiemannSolver rs, const State& Ui, const State& Uj, const V2& A, const V2& w) {
  const Real a = A.norm();
  if (!(a > 0)) return State::Zero();
  return a * numerical_flux<2>(rs, Ui, Uj, V2(A / a), w, gas);
}

// F_w(U) . A = F_E(U) . A - (w . A) U; linear in A.
State F_dot(const State& U, const V2& A, const V2& w) { return Model::ale_flux(U, A, w, gas); }

struct Motion {
  bool lagrangian = false;
  V2 w(const ParticleSet<2>& p, Index i) const { return lagrangian ? velocity(p, i) : V2::Zero(); }
};

// Generic pair sum of the antisymmetric-area methods (Eq. 15 / 73 / 91), written once per
// method below with the method's own area.
Rhs start(const ParticleSet<2>& p, bool moving) {
  Rhs r;
  r.moving = moving;
  r.dVU.setZero(4, p.size());
  if (moving) {
    r.dx.setZero(2, p.size());
    r.dV.setZero(p.size());
  }
  return r;
}

// ---- the methods as the paper writes them ------------------------------------------------------

// MLS-SPH-ALE, Eq. 15, 16 (dx_i/dt = w_i), 20:
// d(V_i U_i)/dt = -sum_j [G_ij - F_w(U_i)] . (V_i grad N_ji - V_j grad N_ij)
// dV_i/dt = sum_j (w_ij - w_i) . (V_i grad N_ji - V_j grad N_ij)
Rhs mls_sph_ale_plain(const ParticleSet<2>& p, const Kernel& W, RiemannSolver rs, Motion m) {
  const Index n = p.size();
  const Table g = mls_gradients(W, p, 1);
  Rhs r = start(p, m.lagrangian);
  for (Index i = 0; i < n; ++i) {
    const State Ui = p.U.col(i);
    const V2 wi = m.w(p, i);
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 A = p.volume[i] * g[i * n + j] - p.volume[j] * g[j * n + i];  // Eq. 81
      const V2 wij = 0.5 * (wi + m.w(p, j));
      r.dVU.col(i) -= flux_dot(rs, Ui, State(p.U.col(j)), A, wij) - F_dot(Ui, A, wi);
      if (r.moving) r.dV[i] += (wij - wi).dot(A);
    }
    if (r.moving) r.dx.col(i) = wi;
  }
  return r;
}

// FVPM, Eq. 73: d(U_i V_i)/dt = -sum_j F_w(U_ij, w_ij) . A_ij with the area of Eq. 78,
// A_ij = int (psi_i grad psi_j - psi_j grad psi_i), by one-point quadrature at the particles
// (Eq. 81): A_ij = V_i grad psi_j(x_i) - V_j grad psi_i(x_j). Volumes by Eq. 20.
Rhs fvpm_plain(const ParticleSet<2>& p, const Kernel& W, RiemannSolver rs, Motion m) {
  const Index n = p.size();
  const Table g = shepard_gradients(W, p);
  Rhs r = start(p, m.lagrangian);
  for (Index i = 0; i < n; ++i) {
    const V2 wi = m.w(p, i);
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 A = p.volume[i] * g[i * n + j] - p.volume[j] * g[j * n + i];
      const V2 wij = 0.5 * (wi + m.w(p, j));
      r.dVU.col(i) -= flux_dot(rs, State(p.U.col(i)), State(p.U.col(j)), A, wij);
      if (r.moving) r.dV[i] += (wij - wi).dot(A);
    }
    if (r.moving) r.dx.col(i) = wi;
  }
  return r;
}

// SPH-ALE (Vila), Eq. 82: d(U_i V_i)/dt = -V_i sum_j V_j (F_i + F_j) . grad_i W_ij. With the
// central flux this is taken literally, both fluxes relative to the interface velocity w_ij;
// with a Riemann solver (F_i + F_j) becomes 2 G_ij. Volumes: dV_i/dt = V_i sum_j V_j
// (w_j - w_i) . grad_i W_ij, positions dx_i/dt = w_i.
Rhs sph_ale_plain(const ParticleSet<2>& p, const Kernel& W, RiemannSolver rs, Motion m) {
  const Index n = p.size();
  Rhs r = start(p, m.lagrangian);
  for (Index i = 0; i < n; ++i) {
    const State Ui = p.U.col(i);
    const V2 wi = m.w(p, i);
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 gW = grad_W(W, p, i, j);
      const State Uj = p.U.col(j);
      const V2 wj = m.w(p, j), wij = 0.5 * (wi + wj);
      State pair;
      if (rs == RiemannSolver::central)
        pair = F_dot(Ui, gW, wij) + F_dot(Uj, gW, wij);
      else
        pair = 2 * flux_dot(rs, Ui, Uj, gW, wij);
      r.dVU.col(i) -= p.volume[i] * p.volume[j] * pair;
      if (r.moving) r.dV[i] += p.volume[i] * p.volume[j] * (wj - wi).dot(gW);
    }
    if (r.moving) r.dx.col(i) = wi;
  }
  return r;
}

// Gizmo-MFV, Eq. 91: d(U_i V_i)/dt = -sum_j G_ij . [V_i psi~_j(x_i) - V_j psi~_i(x_j)] with
// psi~ from Eq. 102 (B_V) or from Hopkins' Eq. 89 (B_H). Volumes by Eq. 20 with the same area.
Rhs gizmo_plain(const ParticleSet<2>& p, const Kernel& W, RiemannSolver rs, Motion m,
                bool hopkins_BH = false) {
  const Index n = p.size();
  const Table g = hopkins_BH ? gizmo_gradients_BH(W, p) : gizmo_gradients_BV(W, p);
  Rhs r = start(p, m.lagrangian);
  for (Index i = 0; i < n; ++i) {
    const V2 wi = m.w(p, i);
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 A = p.volume[i] * g[i * n + j] - p.volume[j] * g[j * n + i];  // Eq. 92
      const V2 wij = 0.5 * (wi + m.w(p, j));
      r.dVU.col(i) -= flux_dot(rs, State(p.U.col(i)), State(p.U.col(j)), A, wij);
      if (r.moving) r.dV[i] += (wij - wi).dot(A);
    }
    if (r.moving) r.dx.col(i) = wi;
  }
  return r;
}

// FPM, Eq. 113: dU_i/dt = -2 sum_j grad N_ji . ((G_E)_ij - (F_E)_i), MLS (FLS at fixed points),
// w = 0, no volumes. Returned as dU_i/dt (compare with the operator's d(V_i U_i)/dt / V_i).
Eigen::Matrix<Real, 4, Eigen::Dynamic> fpm_plain(const ParticleSet<2>& p, const Table& g,
                                                 RiemannSolver rs) {
  const Index n = p.size();
  Eigen::Matrix<Real, 4, Eigen::Dynamic> dU = Eigen::Matrix<Real, 4, Eigen::Dynamic>::Zero(4, n);
  const V2 zero = V2::Zero();
  for (Index i = 0; i < n; ++i) {
    const State Ui = p.U.col(i);
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 gji = g[i * n + j];
      dU.col(i) -= 2 * (flux_dot(rs, Ui, State(p.U.col(j)), gji, zero) - F_dot(Ui, gji, zero));
    }
  }
  return dU;
}

Eigen::Matrix<Real, 4, Eigen::Dynamic> per_volume(const Rhs& r, const ParticleSet<2>& p) {
  Eigen::Matrix<Real, 4, Eigen::Dynamic> dU = r.dVU;
  for (Index i = 0; i < p.size(); ++i) dU.col(i) /= p.volume[i];
  return dU;
}

SchemeSettings paper_form(const std::string& preset, const std::string& riemann) {
  SchemeSettings s = scheme_preset(preset);
  s.riemann = riemann_solver_from_string(riemann);
  s.reconstruction = Reconstruction::first_order;  // the paper's single state per particle
  s.limiter = Limiter::none;
  s.low_mach = LowMachFix::none;  // the paper's plain Riemann flux, no low-Mach correction
  // the paper's Eq. 81 areas; the consistent and closed corrections are ours
  // (tests/test_area_correction.cpp)
  if (s.area == AreaForm::consistent || s.area == AreaForm::consistent_conservative ||
      s.area == AreaForm::closed)
    s.area = AreaForm::antisymmetric;
  s.volume_relaxation = 0;  // Eq. 20 alone; the volume relaxation is ours too
  return s;
}

const std::vector<std::string> solvers = {"central", "rusanov", "hllc", "roe"};

}  // namespace

TEST_CASE("mls-sph-ale with scheme.area = antisymmetric is Eq. 15 with the areas of Eq. 81",
          "[presets]") {
  const CloudSpec c;
  const auto p = make_cloud(c);
  const Kernel W(c.kernel, 2);
  for (bool lagrangian : {false, true})
    for (const auto& rs : solvers) {
      SchemeSettings s = paper_form("mls-sph-ale", rs);
      if (lagrangian) s.transport = Transport::lagrangian;
      const Real d = rel_diff(mls_sph_ale_plain(p, W, riemann_solver_from_string(rs), {lagrangian}),
                              operator_rhs(p, s));
      INFO("mls-sph-ale " << rs << (lagrangian ? " lagrangian" : " eulerian") << ": " << d);
      std::printf("equivalence mls-sph-ale %-8s %-10s rel diff %.2e\n", rs.c_str(),
                  lagrangian ? "lagrangian" : "eulerian", d);
      CHECK(d < 1e-12);
    }
}

TEST_CASE("fvpm is Eq. 73 with Shepard functions and the one-point area of Eq. 78/81",
          "[presets]") {
  const CloudSpec c;
  const auto p = make_cloud(c);
  const Kernel W(c.kernel, 2);
  for (const auto& rs : solvers) {
    const Real d = rel_diff(fvpm_plain(p, W, riemann_solver_from_string(rs), {true}),
                            operator_rhs(p, paper_form("fvpm", rs)));
    INFO("fvpm " << rs << ": " << d);
    std::printf("equivalence fvpm        %-8s lagrangian rel diff %.2e\n", rs.c_str(), d);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("sph-ale is Eq. 82: central flux literally, Riemann flux as 2 V_i V_j G_ij grad W",
          "[presets]") {
  const CloudSpec c;
  const auto p = make_cloud(c);
  const Kernel W(c.kernel, 2);
  for (const auto& rs : solvers) {
    const Real d = rel_diff(sph_ale_plain(p, W, riemann_solver_from_string(rs), {true}),
                            operator_rhs(p, paper_form("sph-ale", rs)));
    INFO("sph-ale " << rs << ": " << d);
    std::printf("equivalence sph-ale     %-8s lagrangian rel diff %.2e\n", rs.c_str(), d);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("gizmo-mfv is Eq. 91 with the renormalised kernel gradients of Eq. 102 (B_V, Eq. 99)",
          "[presets]") {
  const CloudSpec c;
  const auto p = make_cloud(c);
  const Kernel W(c.kernel, 2);
  for (const auto& rs : solvers) {
    const Real d = rel_diff(gizmo_plain(p, W, riemann_solver_from_string(rs), {true}),
                            operator_rhs(p, paper_form("gizmo-mfv", rs)));
    INFO("gizmo-mfv " << rs << ": " << d);
    std::printf("equivalence gizmo-mfv   %-8s lagrangian rel diff %.2e\n", rs.c_str(), d);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("fpm is Eq. 113 with MLS gradients on a fixed cloud", "[presets]") {
  const CloudSpec c;
  const auto p = make_cloud(c);
  const Kernel W(c.kernel, 2);
  const Table g = mls_gradients(W, p, 1);
  for (const auto& rs : solvers) {
    const Real d = rel_diff(fpm_plain(p, g, riemann_solver_from_string(rs)),
                            per_volume(operator_rhs(p, paper_form("fpm", rs)), p));
    INFO("fpm " << rs << ": " << d);
    std::printf("equivalence fpm         %-8s eulerian   rel diff %.2e\n", rs.c_str(), d);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("Eq. 115: FPM equals Eulerian MLS-SPH-ALE on a uniform lattice only", "[presets]") {
  // Eq. 114 -> 115 needs V_i = V_j and grad N_ij = -grad N_ji.
  for (const auto& rs : {std::string("hllc"), std::string("central")}) {
    CloudSpec lattice;
    lattice.jitter = 0;
    lattice.vary_volumes = false;
    const auto pl = make_cloud(lattice);
    const Real on = rel_diff(per_volume(operator_rhs(pl, paper_form("fpm", rs)), pl),
                             per_volume(operator_rhs(pl, paper_form("mls-sph-ale", rs)), pl));
    CloudSpec jit;
    jit.vary_volumes = false;  // generator volumes: equal; only the cloud is irregular
    const auto pj = make_cloud(jit);
    const Real off = rel_diff(per_volume(operator_rhs(pj, paper_form("fpm", rs)), pj),
                              per_volume(operator_rhs(pj, paper_form("mls-sph-ale", rs)), pj));
    const auto pv = make_cloud(CloudSpec{});
    const Real off_v = rel_diff(per_volume(operator_rhs(pv, paper_form("fpm", rs)), pv),
                                per_volume(operator_rhs(pv, paper_form("mls-sph-ale", rs)), pv));
    std::printf(
        "Eq. 115 fpm vs mls-sph-ale %-8s lattice %.2e, jitter 0.3 %.2e, "
        "jitter 0.3 + volumes +-20%% %.2e\n",
        rs.c_str(), on, off, off_v);
    INFO(rs << " lattice " << on << " jittered " << off << " jittered, varied V " << off_v);
    CHECK(on < 1e-12);
    CHECK(off > 0.1);    // measured 0.23-0.26
    CHECK(off_v > 0.1);  // measured 0.13-0.14
  }
}

TEST_CASE("Eq. 116-117: with kernel gradients FPM equals MLS-SPH-ALE on any cloud", "[presets]") {
  const auto p = make_cloud(CloudSpec{});
  for (const auto& rs : solvers) {
    SchemeSettings f = paper_form("fpm", rs), m = paper_form("mls-sph-ale", rs);
    for (SchemeSettings* s : {&f, &m}) {
      s->approx.gradient = GradientStrategy::kernel;
      s->approx.degree = 0;
    }
    const Real d = rel_diff(per_volume(operator_rhs(p, f), p), per_volume(operator_rhs(p, m), p));
    std::printf("Eq. 117 fpm vs mls-sph-ale, kernel gradients, %-8s jittered: %.2e\n", rs.c_str(),
                d);
    INFO(rs << ": " << d);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("Eq. 84-85: kernel-gradient areas only approximate the MLS areas", "[presets]") {
  // Eq. 83 -> 86: SPH-ALE (and Gizmo-MFV, FVPM) replace grad N_ji by V_j grad_i W_ij
  // (renormalised by B_V for Gizmo, Shepard for FVPM). Against MLS-SPH-ALE with MLS degree 1,
  // same flux form, Lagrangian motion and solver, the difference is an approximation error with
  // no exact condition: measured on a lattice and on jittered clouds at two resolutions (fixed
  // h/dx), with the paper's G_ij - F_i of Eq. 83/86 (asserted) and with plain G_ij (printed:
  // there the consistency defect sum_j A_ij != 0 of every non-MLS area dominates).
  for (FluxForm flux : {FluxForm::g_minus_fi, FluxForm::g}) {
    for (Real jitter : {0.0, 0.3}) {
      for (Index n : {10, 20}) {
        CloudSpec c;
        c.n = n;
        c.jitter = jitter;
        c.vary_volumes = false;
        const auto p = make_cloud(c);
        auto with = [&](const std::string& preset) {
          SchemeSettings s = paper_form(preset, "hllc");
          s.flux = flux;
          s.transport = Transport::lagrangian;
          return operator_rhs(p, s).dVU;
        };
        const auto ref = with("mls-sph-ale");
        const Real sph = rel_diff(with("sph-ale"), ref);
        const Real giz = rel_diff(with("gizmo-mfv"), ref);
        const Real fvpm = rel_diff(with("fvpm"), ref);
        std::printf(
            "Eq. 84-85 vs mls-sph-ale (flux %-10s lagrangian, hllc) n %2ld jitter %.1f: "
            "sph-ale %.2e, gizmo-mfv %.2e, fvpm %.2e\n",
            to_string(flux).c_str(), static_cast<long>(n), jitter, sph, giz, fvpm);
        INFO(to_string(flux) << " n " << n << " jitter " << jitter << ": sph-ale " << sph
                             << ", gizmo " << giz << ", fvpm " << fvpm);
        if (flux != FluxForm::g_minus_fi) continue;
        if (jitter == 0) {
          CHECK(sph > 5e-3);  // measured 1.6e-2: the lattice kernel sum misses the moments
          CHECK(giz > 1e-5);  // measured 3e-4..5e-4
          CHECK(giz < 0.1 * sph);
        } else {
          CHECK(sph > 0.1);  // measured 0.32 (n = 10), 0.76 (n = 20)
          CHECK(giz > 0.1);  // measured 0.30, 0.71: does not shrink with resolution
        }
      }
    }
  }
}

TEST_CASE("Eq. 86 vs 82: the self-contribution F_i drops out of the kernel form on a lattice only",
          "[presets]") {
  // sum_j F_i . 2 V_i V_j grad_i W_ij = 2 V_i F_i . sum_j V_j grad_i W_ij: zero by symmetry on a
  // lattice, O(1) on a jittered cloud (kernel gradients lack the partition of nullity).
  Real on = 0, off = 0;
  for (Real jitter : {0.0, 0.3}) {
    CloudSpec c;
    c.jitter = jitter;
    c.vary_volumes = false;
    const auto p = make_cloud(c);
    SchemeSettings g = paper_form("sph-ale", "hllc"), gf = g;
    gf.flux = FluxForm::g_minus_fi;
    (jitter == 0 ? on : off) = rel_diff(operator_rhs(p, gf).dVU, operator_rhs(p, g).dVU);
  }
  std::printf("Eq. 86 vs 82 (sph-ale, g_minus_fi vs g): lattice %.2e, jitter 0.3 %.2e\n", on, off);
  CHECK(on < 1e-12);
  CHECK(off > 0.1);  // measured 1.03
}

TEST_CASE(
    "Eq. 100: Hopkins' B_H and the B_V of Eq. 102 agree only for a Gaussian kernel and "
    "equal volumes",
    "[presets]") {
  // Eq. 100 identifies B_H (x_j - x_i) psi_j(x_i) with B_V grad_i W_ij V_j. Both are
  // renormalisations of radial weights times (x_j - x_i): W_ij / omega_i and -W'(r)/r V_j. They
  // coincide when the weights are proportional in j, i.e. -W'/r ~ W (Gaussian, truncation
  // included) and V_j = const.
  for (KernelType k : {KernelType::gaussian, KernelType::wendland_c4}) {
    for (bool vary : {false, true}) {
      CloudSpec c;
      c.kernel = k;
      c.vary_volumes = vary;
      const auto p = make_cloud(c);
      const Kernel W(k, 2);
      SchemeSettings s = paper_form("gizmo-mfv", "hllc");
      s.approx.kernel = k;
      const Rhs op = operator_rhs(p, s);
      const Real d = rel_diff(gizmo_plain(p, W, RiemannSolver::hllc, {true}, true).dVU, op.dVU);
      std::printf("Eq. 100 gizmo B_H vs B_V, %-11s volumes %-8s jitter 0.3: %.2e\n",
                  to_string(k).c_str(), vary ? "+-20%" : "equal", d);
      INFO(to_string(k) << (vary ? " varied V" : " equal V") << ": " << d);
      if (k == KernelType::gaussian && !vary)
        CHECK(d < 1e-12);
      else
        CHECK(d > 0.05);  // measured 0.15-0.22
    }
  }
}
