// The batched HLLC pair kernel of AdvectiveTerm (advective_term.cpp), included there twice:
// once compiled for the build's instruction set and once under #pragma GCC target("avx2"),
// chosen at run time. No include guard on purpose; the includer opens the namespace.
//
// Four pairs at a time in the lanes of GCC/Clang vector types (two SSE2 registers each in the
// generic x86-64 build, one AVX register in the AVX2 copy). Every lane performs the IEEE
// operations of the scalar path (AdvectiveTerm::extrapolate, the positivity fallback,
// thornber_correct, Euler::to_conserved, Hllc::flux with Einfeldt speeds), in the same order and
// without contraction (neither SSE2 nor the AVX2 copy has FMA instructions), so each flux has
// the same bits as the per-pair code (tests/test_advective_batch.cpp checks it). A build with
// FMA enabled (-march=native) contracts the two paths differently.
// Branches become selects: both sides are computed and each lane keeps the one the scalar code
// would take.
#ifndef MLSALE_LANES
#define MLSALE_LANES inline __attribute__((always_inline))
#endif

constexpr int W = 4;
typedef double vd __attribute__((vector_size(8 * W)));
typedef long long vm __attribute__((vector_size(8 * W)));

MLSALE_LANES vd sel(vm m, vd a, vd b) { return (vd)((m & (vm)a) | (~m & (vm)b)); }
MLSALE_LANES vd splat(double x) { return vd{} + x; }
MLSALE_LANES vd vsqrt(vd x) {
#if defined(__AVX__) || MLSALE_BATCH_AVX  // (#pragma GCC target does not define __AVX__)
  return (vd)_mm256_sqrt_pd((__m256d)x);
#elif defined(__SSE2__)
  __m128d lo, hi;
  std::memcpy(&lo, &x, 16);
  std::memcpy(&hi, reinterpret_cast<const char*>(&x) + 16, 16);
  lo = _mm_sqrt_pd(lo);
  hi = _mm_sqrt_pd(hi);
  vd r;
  std::memcpy(&r, &lo, 16);
  std::memcpy(reinterpret_cast<char*>(&r) + 16, &hi, 16);
  return r;
#else
  vd r;
  for (int l = 0; l < W; ++l) r[l] = std::sqrt(x[l]);
  return r;
#endif
}
// std::min(a, b) and std::max(a, b): (b < a) ? b : a and (a < b) ? b : a.
MLSALE_LANES vd vmin(vd a, vd b) { return sel(b < a, b, a); }
MLSALE_LANES vd vmax(vd a, vd b) { return sel(a < b, b, a); }
MLSALE_LANES vm finite(vd x) { return (x - x) == 0.0; }

// Dim = 2: nvar = 4, (rho, u, v, p) primitive and (rho, rho u, rho v, rho E) conserved;
// Dim = 3: nvar = 5 with w and rho w. Sums over the components run left to right from the first,
// as Eigen's fixed-size dot() and squaredNorm() do ((a0 b0 + a1 b1) + a2 b2), and extrapolations
// from 0 as AdvectiveTerm::extrapolate's loop does; in 2D these are the operations the 2D kernel
// always did.
template <int Dim>
struct Inputs {
  const Real* prim;  // nvar per particle
  const Real* grad;  // nvar Dim per particle (d q_v/d x_a at v + nvar a), nullptr: first order
  const Real* phi;   // nvar per particle
  const std::int32_t* i;
  const std::int32_t* j;
  const Real* anorm;
  const Real* n[Dim];     // component a of pair q at n[a][q]
  const Real* half[Dim];  // the same
  const IdealGas& gas;
};

MLSALE_LANES vd load(const Real* p) {
  vd r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
MLSALE_LANES void store(Real* p, vd x) { std::memcpy(p, &x, sizeof x); }
// Element v of the records of four particles (stride doubles each).
MLSALE_LANES vd gather(const Real* base, const Index* idx, int stride, int v) {
  return vd{base[stride * idx[0] + v], base[stride * idx[1] + v], base[stride * idx[2] + v],
            base[stride * idx[3] + v]};
}
// sum_a a[a] b[a], left to right (Vec<Dim>::dot)
template <int Dim>
MLSALE_LANES vd dot(const vd* a, const vd* b) {
  vd s = a[0] * b[0];
  for (int k = 1; k < Dim; ++k) s = s + a[k] * b[k];
  return s;
}

template <int Dim>
struct Side {  // riemann_detail::SideState<Dim> in lanes
  vd rho, u[Dim], un, p, c, H;
};

template <int Dim>
MLSALE_LANES Side<Dim> side_state(const vd* U, const vd* n, Real gamma) {
  Side<Dim> s;
  s.rho = U[0];
  for (int a = 0; a < Dim; ++a) s.u[a] = U[1 + a] / s.rho;
  s.un = dot<Dim>(s.u, n);
  s.p = (gamma - 1.0) * (U[Dim + 1] - 0.5 * dot<Dim>(U + 1, U + 1) / U[0]);  // Euler::pressure
  s.c = vsqrt(gamma * s.p / s.rho);
  s.H = (U[Dim + 1] + s.p) / s.rho;
  return s;
}

// |A_ij| G_ij of the table pairs q .. q + W - 1: component v of lane l into out[v][q + l], w the
// interface velocities (component a of lane l at w[W a + l]).
template <int Dim, bool LowMach>
void hllc(const Inputs<Dim>& in, Index q, const Real* w, Real* const out[Dim + 2]) {
  static_assert(W == 4, "the gathers below name four lanes");
  constexpr int nvar = Dim + 2, E = Dim + 1;
  const Real gamma = in.gas.gamma;
  const Index ii[4] = {in.i[q], in.i[q + 1], in.i[q + 2], in.i[q + 3]};
  const Index jj[4] = {in.j[q], in.j[q + 1], in.j[q + 2], in.j[q + 3]};
  vd n[Dim], wv[Dim];
  for (int a = 0; a < Dim; ++a) {
    n[a] = load(in.n[a] + q);
    wv[a] = load(w + W * a);
  }
  const vd an = load(in.anorm + q);
  vd qi[nvar], qj[nvar], qL[nvar], qR[nvar];
  for (int v = 0; v < nvar; ++v) {
    qi[v] = gather(in.prim, ii, nvar, v);
    qj[v] = gather(in.prim, jj, nvar, v);
  }
  if (in.grad) {
    // Linear reconstruction (AdvectiveTerm::extrapolate): q + phi (0 + g_0 s_0 + g_1 s_1 ...),
    // s = half from i and -half from j; then the positivity fallback to first order.
    vd h[Dim];
    for (int a = 0; a < Dim; ++a) h[a] = load(in.half[a] + q);
    for (int v = 0; v < nvar; ++v) {
      vd dL = 0.0 + gather(in.grad, ii, nvar * Dim, v) * h[0];
      vd dR = 0.0 + gather(in.grad, jj, nvar * Dim, v) * -h[0];
      for (int a = 1; a < Dim; ++a) {
        dL = dL + gather(in.grad, ii, nvar * Dim, nvar * a + v) * h[a];
        dR = dR + gather(in.grad, jj, nvar * Dim, nvar * a + v) * -h[a];
      }
      qL[v] = qi[v] + gather(in.phi, ii, nvar, v) * dL;
      qR[v] = qj[v] + gather(in.phi, jj, nvar, v) * dR;
    }
    vm ok = (qL[0] > 0.0) & (qL[E] > 0.0) & (qR[0] > 0.0) & (qR[E] > 0.0);
    for (int v = 0; v < nvar; ++v) ok &= finite(qL[v]) & finite(qR[v]);
    for (int v = 0; v < nvar; ++v) {
      qL[v] = sel(ok, qL[v], qi[v]);
      qR[v] = sel(ok, qR[v], qj[v]);
    }
  } else {
    for (int v = 0; v < nvar; ++v) {
      qL[v] = qi[v];
      qR[v] = qj[v];
    }
  }
  if (LowMach) {  // thornber_correct<Dim>
    const vd mL = vsqrt(dot<Dim>(qL + 1, qL + 1)) / vsqrt(gamma * qL[E] / qL[0]);
    const vd mR = vsqrt(dot<Dim>(qR + 1, qR + 1)) / vsqrt(gamma * qR[E] / qR[0]);
    const vd z = vmin(splat(1.0), vmax(mL, mR));
    for (int a = 1; a <= Dim; ++a) {
      const vd mean = 0.5 * (qL[a] + qR[a]), jump = (0.5 * z) * (qL[a] - qR[a]);
      qL[a] = mean + jump;
      qR[a] = mean - jump;
    }
  }
  // Euler::to_conserved
  vd UL[nvar], UR[nvar];
  UL[0] = qL[0];
  UR[0] = qR[0];
  for (int a = 1; a <= Dim; ++a) {
    UL[a] = qL[0] * qL[a];
    UR[a] = qR[0] * qR[a];
  }
  UL[E] = qL[E] / (gamma - 1.0) + 0.5 * qL[0] * dot<Dim>(qL + 1, qL + 1);
  UR[E] = qR[E] / (gamma - 1.0) + 0.5 * qR[0] * dot<Dim>(qR + 1, qR + 1);

  // Hllc::flux with Einfeldt speeds. Its fallback to Einfeldt speeds when S* leaves (S_L, S_R)
  // recomputes the same speeds here, so it is left out.
  const Side<Dim> L = side_state<Dim>(UL, n, gamma), R = side_state<Dim>(UR, n, gamma);
  const vd xi = dot<Dim>(wv, n);
  vd SL, SR;
  {  // RoeAverage
    const vd sl = vsqrt(L.rho), sr = vsqrt(R.rho);
    const vd inv = 1.0 / (sl + sr);
    vd u[Dim];
    for (int a = 0; a < Dim; ++a) u[a] = (sl * L.u[a] + sr * R.u[a]) * inv;
    const vd H = (sl * L.H + sr * R.H) * inv;
    const vd un = dot<Dim>(u, n);
    const vd c = vsqrt(vmax((gamma - 1.0) * (H - 0.5 * dot<Dim>(u, u)), splat(1e-300)));
    SL = vmin(L.un - L.c, un - c);
    SR = vmax(R.un + R.c, un + c);
  }
  const vd mL = L.rho * (SL - L.un), mR = R.rho * (SR - R.un);
  const vd Sstar = (R.p - L.p + mL * L.un - mR * R.un) / (mL - mR);

  // The side K whose flux the scalar code returns: L when xi <= S_L, R when xi >= S_R, else L
  // when xi <= S*; the star states only strictly inside the fan.
  const vm outer_l = xi <= SL, outer_r = ~outer_l & (xi >= SR);
  const vm star = ~(outer_l | outer_r);
  const vm use_l = outer_l | (star & (xi <= Sstar));
  vd U[nvar], ku[Dim];
  for (int v = 0; v < nvar; ++v) U[v] = sel(use_l, UL[v], UR[v]);
  for (int a = 0; a < Dim; ++a) ku[a] = sel(use_l, L.u[a], R.u[a]);
  const vd rho = sel(use_l, L.rho, R.rho), un = sel(use_l, L.un, R.un);
  const vd p = sel(use_l, L.p, R.p), S = sel(use_l, SL, SR);
  // Euler::flux(U, p, n)
  const vd fun = dot<Dim>(U + 1, n) / U[0];
  vd F[nvar];
  F[0] = U[0] * fun;
  for (int a = 0; a < Dim; ++a) F[1 + a] = U[1 + a] * fun + p * n[a];
  F[E] = (U[E] + p) * fun;
  // Star state of side K
  const vd f = rho * (S - un) / (S - Sstar);
  vd Us[nvar];
  Us[0] = f;
  for (int a = 0; a < Dim; ++a) Us[1 + a] = f * (ku[a] + (Sstar - un) * n[a]);
  Us[E] = f * (U[E] / rho + (Sstar - un) * (Sstar + p / (rho * (S - un))));
  for (int v = 0; v < nvar; ++v) {
    const vd G = sel(star, F[v] + S * (Us[v] - U[v]) - xi * Us[v], F[v] - xi * U[v]);
    store(out[v] + q, an * G);
  }
}
