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

}  // namespace mlsale
