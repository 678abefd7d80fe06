#include "approx/mls.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

namespace {

constexpr int max_basis = 20;  // degree 3 in 3D
using BasisVec = Eigen::Matrix<Real, Eigen::Dynamic, 1, 0, max_basis, 1>;
using BasisMat = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, 0, max_basis, max_basis>;

// Monomial exponents ordered by total degree: 1, x, y, x^2, xy, y^2, ...
template <int Dim>
struct Monomials {
  std::vector<std::array<int, Dim>> exps;
  std::array<int, Dim> linear{};                 // index of x_a
  std::array<std::array<int, Dim>, Dim> quad{};  // index of x_a x_b
  explicit Monomials(int degree) {
    for (int total = 0; total <= degree; ++total) {
      std::array<int, Dim> e{};
      add(e, 0, total);
    }
    for (std::size_t m = 0; m < exps.size(); ++m) {
      int sum = 0;
      for (int a = 0; a < Dim; ++a) sum += exps[m][a];
      if (sum == 1)
        for (int a = 0; a < Dim; ++a)
          if (exps[m][a] == 1) linear[a] = static_cast<int>(m);
      if (sum == 2)
        for (int a = 0; a < Dim; ++a)
          for (int b = 0; b < Dim; ++b) {
            std::array<int, Dim> t{};
            t[a] += 1;
            t[b] += 1;
            if (t == exps[m]) quad[a][b] = static_cast<int>(m);
          }
    }
  }
  void add(std::array<int, Dim>& e, int dim, int remaining) {
    if (dim == Dim - 1) {
      e[dim] = remaining;
      exps.push_back(e);
      return;
    }
    for (int k = remaining; k >= 0; --k) {
      e[dim] = k;
      add(e, dim + 1, remaining - k);
    }
  }
  void eval(const Vec<Dim>& y, BasisVec& p) const {
    const int m = static_cast<int>(exps.size());
    p.resize(m);
    for (int k = 0; k < m; ++k) {
      Real v = 1;
      for (int a = 0; a < Dim; ++a)
        for (int e = 0; e < exps[k][a]; ++e) v *= y[a];
      p[k] = v;
    }
  }
};

template <int Dim>
std::string where(Index i, const Vec<Dim>& xi) {
  std::ostringstream m;
  m << "particle " << i << " at (";
  for (int a = 0; a < Dim; ++a) m << (a ? ", " : "") << xi[a];
  m << ")";
  return m.str();
}

// MLS at a point c from displacements d_k = x_k - c. Writes N_k, grad N_k (and diffuse
// Hessian weights when hess != nullptr). Returns false with a message when singular.
template <int Dim>
bool mls_kernel(const Monomials<Dim>& mono, const Vec<Dim>* d, int n, Real h, const Kernel& W,
                Real min_rcond, Real* N, Vec<Dim>* G,
                Eigen::Matrix<Real, Dim*(Dim + 1) / 2, 1>* hess, std::string& why,
                std::vector<BasisVec>& P, std::vector<Real>& w, std::vector<Vec<Dim>>& dw) {
  const int m = static_cast<int>(mono.exps.size());
  P.resize(n);
  w.resize(n);
  dw.resize(n);
  BasisMat M = BasisMat::Zero(m, m);
  std::array<BasisMat, Dim> dM;
  for (int a = 0; a < Dim; ++a) dM[a] = BasisMat::Zero(m, m);
  int support = 0;
  for (int k = 0; k < n; ++k) {
    const Real r = d[k].norm();
    mono.eval(d[k] / h, P[k]);
    w[k] = W.value(r, h);
    // d/dx of W(|x - x_k|) at x = c, with x_k - c = d_k
    dw[k] = (r > 0) ? Vec<Dim>((-W.derivative(r, h) / r) * d[k]) : Vec<Dim>::Zero();
    if (w[k] <= 0) continue;
    ++support;
    const BasisMat ppt = P[k] * P[k].transpose();
    M.noalias() += w[k] * ppt;
    for (int a = 0; a < Dim; ++a) dM[a].noalias() += dw[k][a] * ppt;
  }
  if (support < m) {
    why = "too few neighbours: " + std::to_string(support) + " inside the support, the basis of " +
          std::to_string(m) + " monomials needs at least " + std::to_string(m);
    return false;
  }
  Eigen::LLT<BasisMat> llt(M);
  const Real rc = llt.info() == Eigen::Success ? llt.rcond() : 0.0;
  if (!(rc >= min_rcond)) {
    std::ostringstream s;
    s << "singular MLS moment matrix (reciprocal condition " << rc << " < " << min_rcond
      << ") with " << support << " neighbours inside the support";
    why = s.str();
    return false;
  }
  BasisVec e0 = BasisVec::Zero(m);
  e0[0] = 1;
  const BasisVec gamma = llt.solve(e0);
  std::array<BasisVec, Dim> q;  // eta_a - zeta_a
  for (int a = 0; a < Dim; ++a) {
    BasisVec rhs = dM[a] * gamma;
    if (m > 1) rhs[mono.linear[a]] -= 1.0 / h;
    q[a] = -llt.solve(rhs);
  }
  constexpr int nh = Dim * (Dim + 1) / 2;
  std::array<BasisVec, nh> hrow;
  if (hess) {
    int c = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = a; b < Dim; ++b) {
        BasisVec e = BasisVec::Zero(m);
        e[mono.quad[a][b]] = (a == b ? 2.0 : 1.0) / (h * h);
        hrow[c++] = llt.solve(e);
      }
  }
  for (int k = 0; k < n; ++k) {
    const Real gp = gamma.dot(P[k]);
    N[k] = gp * w[k];
    for (int a = 0; a < Dim; ++a) G[k][a] = q[a].dot(P[k]) * w[k] + gp * dw[k][a];
    if (hess)
      for (int c = 0; c < nh; ++c) hess[k][c] = hrow[c].dot(P[k]) * w[k];
  }
  return true;
}

}  // namespace

int basis_size(int dim, int degree) {
  int num = 1, den = 1;
  for (int k = 1; k <= dim; ++k) {
    num *= degree + k;
    den *= k;
  }
  return num / den;
}

GradientStrategy gradient_strategy_from_string(const std::string& name) {
  if (name == "mls") return GradientStrategy::mls;
  if (name == "shepard") return GradientStrategy::shepard;
  if (name == "kernel") return GradientStrategy::kernel;
  if (name == "renormalized_kernel") return GradientStrategy::renormalized_kernel;
  throw ConfigError("unknown gradient strategy '" + name +
                    "'; choose one of mls, shepard, kernel, renormalized_kernel");
}

std::string to_string(GradientStrategy g) {
  switch (g) {
    case GradientStrategy::mls:
      return "mls";
    case GradientStrategy::shepard:
      return "shepard";
    case GradientStrategy::kernel:
      return "kernel";
    case GradientStrategy::renormalized_kernel:
      return "renormalized_kernel";
  }
  return "?";
}

template <int Dim>
void compute_shape_functions(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                             const Eigen::VectorXd& volume, const Eigen::VectorXd& h,
                             const NeighborList<Dim>& nl, const Kernel& W, const ApproxSettings& s,
                             ShapeFunctions<Dim>& out) {
  const Index n = x.cols();
  const Index np = nl.pairs();
  const bool kernel_grad =
      s.gradient == GradientStrategy::kernel || s.gradient == GradientStrategy::renormalized_kernel;
  const int degree = (s.gradient == GradientStrategy::mls) ? s.degree : 0;
  if (s.degree < 0 || s.degree > 3) throw ConfigError("MLS degree must be between 0 and 3");
  if (s.gradient == GradientStrategy::mls && s.degree < 1)
    throw ConfigError("gradient strategy 'mls' needs degree >= 1 (degree 0 is 'shepard')");
  const bool want_hess = s.hessian && degree >= 2;
  if (s.hessian && !want_hess)
    throw ConfigError(
        "second derivatives (quadratic reconstruction) need gradient = mls with degree >= 2");
  const Monomials<Dim> mono(degree);
  out.value.resize(np);
  out.grad.resize(Dim, np);
  if (want_hess)
    out.hess.resize(ShapeFunctions<Dim>::nhess, np);
  else
    out.hess.resize(ShapeFunctions<Dim>::nhess, 0);
  const Box<Dim>& box = nl.box();

  std::string error;
  bool failed = false;
#pragma omp parallel
  {
    std::vector<Vec<Dim>> d, G;
    std::vector<Real> N;
    std::vector<Eigen::Matrix<Real, ShapeFunctions<Dim>::nhess, 1>> H;
    std::vector<BasisVec> P;
    std::vector<Real> w;
    std::vector<Vec<Dim>> dw;
    std::string why;
#pragma omp for schedule(dynamic, 128)
    for (Index i = 0; i < n; ++i) {
      if (failed) continue;
      const Index b = nl.begin(i), e = nl.end(i);
      const int cnt = static_cast<int>(e - b);
      d.resize(cnt);
      G.resize(cnt);
      N.resize(cnt);
      H.resize(cnt);
      for (int k = 0; k < cnt; ++k) d[k] = box.displacement(x.col(i), x.col(nl.neighbor(b + k)));
      bool ok = mls_kernel<Dim>(mono, d.data(), cnt, h[i], W, s.min_rcond, N.data(), G.data(),
                                want_hess ? H.data() : nullptr, why, P, w, dw);
      if (ok && kernel_grad) {
        // Eq. 84: g_ij = V_j grad_i W_ij; Eq. 99/102: renormalised by (B_V)_i.
        Mat<Dim> C = Mat<Dim>::Zero();
        for (int k = 0; k < cnt; ++k) {
          const Index j = nl.neighbor(b + k);
          G[k] = volume[j] * kernel_gradient<Dim>(W, d[k], h[i]);
          C.noalias() += G[k] * d[k].transpose();
        }
        if (s.gradient == GradientStrategy::renormalized_kernel) {
          Eigen::FullPivLU<Mat<Dim>> lu(C);
          if (!lu.isInvertible() || lu.rcond() < s.min_rcond) {
            ok = false;
            why = "singular renormalisation matrix B_V (Eq. 99)";
          } else {
            // C^{beta gamma} = sum_j d_beta W (x_j - x_i)^gamma V_j; B C = I (Eq. 99), so that
            // sum_j (phi_j - phi_i) g_ij reproduces linear fields exactly.
            const Mat<Dim> B = C.inverse();
            for (int k = 0; k < cnt; ++k) G[k] = B * G[k];
          }
        }
      }
      if (!ok) {
#pragma omp critical(mlsale_mls_error)
        if (!failed) {
          failed = true;
          error = where<Dim>(i, x.col(i)) + " (" + std::to_string(cnt - 1) +
                  " neighbours in its list, smoothing length " + std::to_string(h[i]) + "): " + why;
        }
        continue;
      }
      for (int k = 0; k < cnt; ++k) {
        out.value[b + k] = N[k];
        out.grad.col(b + k) = G[k];
        if (want_hess) out.hess.col(b + k) = H[k];
      }
    }
  }
  if (failed) throw GeometryError(error);
  ++out.builds;
}

template <int Dim>
void mls_at_point(const Vec<Dim>& point, Real h, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                  const NeighborList<Dim>& nl, const Kernel& W, int degree, Real min_rcond,
                  PointShape<Dim>& out) {
  const Monomials<Dim> mono(degree);
  const Box<Dim>& box = nl.box();
  out.index.clear();
  std::vector<Vec<Dim>> d;
  const Real R = W.kappa() * h;
  nl.cells().for_each_candidate(point, [&](Index j) {
    const Vec<Dim> dj = box.displacement(point, x.col(j));
    if (dj.squaredNorm() < R * R) {
      out.index.push_back(j);
      d.push_back(dj);
    }
  });
  const int cnt = static_cast<int>(d.size());
  out.value.resize(cnt);
  out.grad.resize(cnt);
  std::vector<BasisVec> P;
  std::vector<Real> w;
  std::vector<Vec<Dim>> dw;
  std::string why;
  if (!mls_kernel<Dim>(mono, d.data(), cnt, h, W, min_rcond, out.value.data(), out.grad.data(),
                       nullptr, why, P, w, dw)) {
    std::ostringstream m;
    m << "MLS at point (";
    for (int a = 0; a < Dim; ++a) m << (a ? ", " : "") << point[a];
    m << "): " << why;
    throw GeometryError(m.str());
  }
}

#define MLSALE_INSTANTIATE(D)                                                              \
  template void compute_shape_functions<D>(const Eigen::Matrix<Real, D, Eigen::Dynamic>&,  \
                                           const Eigen::VectorXd&, const Eigen::VectorXd&, \
                                           const NeighborList<D>&, const Kernel&,          \
                                           const ApproxSettings&, ShapeFunctions<D>&);     \
  template void mls_at_point<D>(const Vec<D>&, Real,                                       \
                                const Eigen::Matrix<Real, D, Eigen::Dynamic>&,             \
                                const NeighborList<D>&, const Kernel&, int, Real, PointShape<D>&);
MLSALE_INSTANTIATE(1)
MLSALE_INSTANTIATE(2)
MLSALE_INSTANTIATE(3)
#undef MLSALE_INSTANTIATE

}  // namespace mlsale
