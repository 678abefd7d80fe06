#include "analysis/manufactured.hpp"

namespace mlsale {

namespace {

// Forward-mode jet: a value and its derivatives in (x, y, t).
struct Jet {
  Real v = 0, dx = 0, dy = 0, dt = 0;
};
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.dx + b.dx, a.dy + b.dy, a.dt + b.dt}; }
Jet operator*(Jet a, Jet b) {
  return {a.v * b.v, a.dx * b.v + a.v * b.dx, a.dy * b.v + a.v * b.dy, a.dt * b.v + a.v * b.dt};
}
Jet operator*(Real s, Jet a) { return {s * a.v, s * a.dx, s * a.dy, s * a.dt}; }

// f, its first derivatives, and its second space derivatives (xx, xy, yy).
struct Sampled {
  Jet j;
  Real xx = 0, xy = 0, yy = 0;
};

Sampled sample(const Sinusoid& f, Real x, Real y, Real t) {
  const Real th = f.phase(x, y, t), s = std::sin(th), c = std::cos(th);
  const Real gx = 2 * M_PI * f.kx, gy = 2 * M_PI * f.ky;
  Sampled r;
  r.j = {f.a + f.b * s, f.b * gx * c, f.b * gy * c, f.b * f.omega * c};
  r.xx = -f.b * gx * gx * s;
  r.xy = -f.b * gx * gy * s;
  r.yy = -f.b * gy * gy * s;
  return r;
}

}  // namespace

ManufacturedNS2::ManufacturedNS2(const IdealGas& gas, Real T0, Real mu, Real bulk_ratio,
                                 Real prandtl)
    : gas_(gas), mu_(mu), lambda_(mu * (bulk_ratio - 2.0 / 3.0)), k_(mu * gas.cp() / prandtl) {
  //          a         b         kx   ky   omega  phi
  f_[0] = {1.0, 0.2, 1, 1, 1.0, 0.0};       // rho
  f_[1] = {0.4, 0.3, 0, 1, -1.0, 0.5};      // u
  f_[2] = {-0.3, 0.25, 1, 0, 1.5, 1.0};     // v
  f_[3] = {T0, 0.1 * T0, 1, 2, -0.5, 2.0};  // T
}

std::array<Real, 4> ManufacturedNS2::primitive(const Vec<2>& x, Real t) const {
  const Real rho = f_[0].value(x[0], x[1], t), T = f_[3].value(x[0], x[1], t);
  return {rho, f_[1].value(x[0], x[1], t), f_[2].value(x[0], x[1], t), rho * gas_.R * T};
}

void ManufacturedNS2::source(const Vec<2>& xy, Real t, Real* S) const {
  const Real x = xy[0], y = xy[1];
  const Sampled R = sample(f_[0], x, y, t), U = sample(f_[1], x, y, t), V = sample(f_[2], x, y, t),
                T = sample(f_[3], x, y, t);
  const Jet rho = R.j, u = U.j, v = V.j, Tj = T.j;
  const Jet p = gas_.R * (rho * Tj);
  const Jet E = gas_.cv() * Tj + 0.5 * (u * u + v * v);
  const Jet rE = rho * E, H = rE + p;
  // dU/dt + div F (Euler part of Eq. 1).
  const Jet mx = rho * u, my = rho * v;
  const Jet fxx = mx * u + p, fxy = mx * v, fyy = my * v + p;
  const Jet ex = u * H, ey = v * H;
  S[0] = rho.dt + mx.dx + my.dy;
  S[1] = mx.dt + fxx.dx + fxy.dy;
  S[2] = my.dt + fxy.dx + fyy.dy;
  S[3] = rE.dt + ex.dx + ey.dy;
  // - div D: tau = mu (grad u + grad u^T) + lambda div u I, energy flux tau.u + k grad T.
  const Real ux = u.dx, uy = u.dy, vx = v.dx, vy = v.dy, div = ux + vy;
  const Real txx = 2 * mu_ * ux + lambda_ * div, tyy = 2 * mu_ * vy + lambda_ * div;
  const Real txy = mu_ * (uy + vx);
  const Real txx_x = 2 * mu_ * U.xx + lambda_ * (U.xx + V.xy);
  const Real txy_y = mu_ * (U.yy + V.xy);
  const Real txy_x = mu_ * (U.xy + V.xx);
  const Real tyy_y = 2 * mu_ * V.yy + lambda_ * (U.xy + V.yy);
  const Real div_tau_x = txx_x + txy_y, div_tau_y = txy_x + tyy_y;
  const Real work = u.v * div_tau_x + v.v * div_tau_y + txx * ux + txy * (vx + uy) + tyy * vy;
  S[1] -= div_tau_x;
  S[2] -= div_tau_y;
  S[3] -= work + k_ * (T.xx + T.yy);
}

namespace {

// Forward-mode jet in (x, y, z, t): a value, its gradient d[0..2] and its time derivative.
struct Jet3 {
  Real v = 0;
  std::array<Real, 3> d{};
  Real dt = 0;
};
Jet3 operator+(const Jet3& a, const Jet3& b) {
  Jet3 r{a.v + b.v, {}, a.dt + b.dt};
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
Jet3 operator*(const Jet3& a, const Jet3& b) {
  Jet3 r{a.v * b.v, {}, a.dt * b.v + a.v * b.dt};
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
Jet3 operator*(Real s, const Jet3& a) {
  Jet3 r{s * a.v, {}, s * a.dt};
  for (int i = 0; i < 3; ++i) r.d[i] = s * a.d[i];
  return r;
}

// f, its first derivatives and its Hessian in space.
struct Sampled3 {
  Jet3 j;
  Mat<3> hess = Mat<3>::Zero();
};

Sampled3 sample(const Sinusoid3& f, const Vec<3>& x, Real t) {
  const Real th = f.phase(x, t), s = std::sin(th), c = std::cos(th);
  const Vec<3> g(2 * M_PI * f.k[0], 2 * M_PI * f.k[1], 2 * M_PI * f.k[2]);
  Sampled3 r;
  r.j.v = f.a + f.b * s;
  for (int i = 0; i < 3; ++i) r.j.d[i] = f.b * g[i] * c;
  r.j.dt = f.b * f.omega * c;
  r.hess = -f.b * s * (g * g.transpose());
  return r;
}

}  // namespace

ManufacturedNS3::ManufacturedNS3(const IdealGas& gas, Real T0, Real mu, Real bulk_ratio,
                                 Real prandtl)
    : gas_(gas), mu_(mu), lambda_(mu * (bulk_ratio - 2.0 / 3.0)), k_(mu * gas.cp() / prandtl) {
  //          a         b          k          omega  phi
  f_[0] = {1.0, 0.2, {1, 1, 1}, 1.0, 0.0};       // rho
  f_[1] = {0.4, 0.3, {0, 1, 1}, -1.0, 0.5};      // u
  f_[2] = {-0.3, 0.25, {1, 0, 1}, 1.5, 1.0};     // v
  f_[3] = {0.2, 0.2, {1, 1, 0}, 0.8, 1.5};       // w
  f_[4] = {T0, 0.1 * T0, {1, 0, 1}, -0.5, 2.0};  // T
}

std::array<Real, 5> ManufacturedNS3::primitive(const Vec<3>& x, Real t) const {
  const Real rho = f_[0].value(x, t), T = f_[4].value(x, t);
  return {rho, f_[1].value(x, t), f_[2].value(x, t), f_[3].value(x, t), rho * gas_.R * T};
}

void ManufacturedNS3::source(const Vec<3>& x, Real t, Real* S) const {
  std::array<Sampled3, 5> F;
  for (int v = 0; v < 5; ++v) F[v] = sample(f_[v], x, t);
  const Jet3 rho = F[0].j, T = F[4].j;
  const std::array<Jet3, 3> u{F[1].j, F[2].j, F[3].j};
  const Jet3 p = gas_.R * (rho * T);
  const Jet3 E = gas_.cv() * T + 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const Jet3 rE = rho * E, H = rE + p;
  // dU/dt + div F (Euler part of Eq. 1).
  S[0] = rho.dt;
  S[4] = rE.dt;
  for (int a = 0; a < 3; ++a) {
    const Jet3 m = rho * u[a];
    S[0] += m.d[a];
    S[4] += (u[a] * H).d[a];
    S[1 + a] = m.dt + p.d[a];
    for (int b = 0; b < 3; ++b) S[1 + a] += (m * u[b]).d[b];
  }
  // - div D: tau = mu (grad u + grad u^T) + lambda div u I, energy flux tau.u + k grad T.
  Mat<3> G;  // G(a, b) = d u_a / d x_b
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) G(a, b) = u[a].d[b];
  const Real div = G.trace();
  const Mat<3> tau = mu_ * (G + G.transpose()) + lambda_ * div * Mat<3>::Identity();
  // d(div u)/dx_a = sum_b d2 u_b / dx_a dx_b
  Vec<3> grad_div = Vec<3>::Zero();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) grad_div[a] += F[1 + b].hess(a, b);
  Vec<3> div_tau = Vec<3>::Zero();  // sum_b d tau_ab / dx_b
  for (int a = 0; a < 3; ++a) {
    div_tau[a] = lambda_ * grad_div[a];
    for (int b = 0; b < 3; ++b) div_tau[a] += mu_ * (F[1 + a].hess(b, b) + F[1 + b].hess(a, b));
  }
  Real work = 0;  // d(tau_ab u_a)/dx_b
  for (int a = 0; a < 3; ++a) {
    work += u[a].v * div_tau[a];
    for (int b = 0; b < 3; ++b) work += tau(a, b) * G(a, b);
  }
  for (int a = 0; a < 3; ++a) S[1 + a] -= div_tau[a];
  S[4] -= work + k_ * F[4].hess.trace();
}

}  // namespace mlsale
