#include "semidiscrete/operator.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

namespace {
// An inviscid run has no use for separate viscous gradient weights or areas: none are built.
SchemeSettings geometry_settings(SchemeSettings s, bool viscous) {
  if (!viscous) {
    s.viscous_degree = 0;
    s.viscous_area.reset();
  }
  return s;
}
}  // namespace

template <int Dim>
SemiDiscreteOperator<Dim>::SemiDiscreteOperator(const ParticleSet<Dim>& initial,
                                                const Box<Dim>& box, const Boundary<Dim>& boundary,
                                                const SchemeSettings& scheme,
                                                const FlowPhysics<Dim>& physics)
    : n_(initial.size()),
      moving_(scheme.transport != Transport::eulerian),
      scheme_(scheme),
      phys_(physics),
      riemann_(scheme.riemann),
      p_(initial),
      geom_(box, boundary, geometry_settings(scheme, physics.viscous())) {
  scheme_.validate();
  size_ = n_ * nvar + (moving_ ? n_ * (Dim + 1) : 0);
  prim_.resize(nvar, n_);
  w_.setZero(Dim, n_);
  if (scheme_.reconstruction != Reconstruction::first_order) grad_.setZero(nvar * Dim, n_);
  if (scheme_.reconstruction == Reconstruction::quadratic)
    hess_.setZero(nvar * Dim * (Dim + 1) / 2, n_);
  phi_.setOnes(nvar, n_);
  geom_.update(p_.x, p_.volume, p_.h);
  ++counters_.geometry_updates;
  if (moving_ && scheme_.volume_relaxation > 0) {
    volume_ratio_.setZero(n_);
    relax_sound_.setZero(n_);
  }

  phys_.validate();
  viscous_ = phys_.viscous();
  if (viscous_) {
    wv_.setZero(Dim + 1, n_);
    wgrad_.setZero((Dim + 1) * Dim, n_);
    self_coef_.setZero(Dim, n_);
    const auto& nl = geom_.neighbors();
    const auto& vg = geom_.viscous_grad();
    for (Index i = 0; i < n_; ++i)
      for (Index k = nl.begin(i); k < nl.end(i); ++k)
        if (nl.neighbor(k) != i) self_coef_.col(i) -= vg.col(k);
  }
}

template <int Dim>
std::vector<Real> SemiDiscreteOperator<Dim>::initial_state() const {
  std::vector<Real> y(static_cast<std::size_t>(size_));
  for (Index i = 0; i < n_; ++i) {
    for (int v = 0; v < nvar; ++v) y[i * nvar + v] = p_.volume[i] * p_.U(v, i);
    if (moving_) {
      for (int a = 0; a < Dim; ++a) y[n_ * nvar + i * Dim + a] = p_.x(a, i);
      y[n_ * (nvar + Dim) + i] = p_.volume[i];
    }
  }
  return y;
}

template <int Dim>
ParticleSet<Dim> SemiDiscreteOperator<Dim>::particles_of(const Real* y) const {
  ParticleSet<Dim> out = p_;
  for (Index i = 0; i < n_; ++i) {
    if (moving_) {
      Vec<Dim> x;
      for (int a = 0; a < Dim; ++a) x[a] = y[n_ * nvar + i * Dim + a];
      out.x.col(i) = geom_.box().wrap(x);
      out.volume[i] = y[n_ * (nvar + Dim) + i];
    }
    for (int v = 0; v < nvar; ++v) out.U(v, i) = y[i * nvar + v] / out.volume[i];
  }
  return out;
}

template <int Dim>
typename SemiDiscreteOperator<Dim>::State SemiDiscreteOperator<Dim>::totals(const Real* y) const {
  State s = State::Zero();
  for (Index i = 0; i < n_; ++i)
    for (int v = 0; v < nvar; ++v) s[v] += y[i * nvar + v];
  return s;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::sync_geometry(const Real* y) {
  if (!moving_) return;
  // f_E and f_I of one state (method = explicit sums them) share one geometry update.
  const Real* motion = y + n_ * nvar;
  const std::size_t nm = static_cast<std::size_t>(n_ * (Dim + 1));
  if (synced_.size() == nm && std::equal(motion, motion + nm, synced_.begin())) return;
  synced_.assign(motion, motion + nm);
  for (Index i = 0; i < n_; ++i) {
    Vec<Dim> x;
    for (int a = 0; a < Dim; ++a) x[a] = y[n_ * nvar + i * Dim + a];
    p_.x.col(i) = geom_.box().wrap(x);
    p_.volume[i] = y[n_ * (nvar + Dim) + i];
    if (!(p_.volume[i] > 0))
      fail_state(std::numeric_limits<Real>::quiet_NaN(), i, "non-positive volume");
  }
  geom_.update(p_.x, p_.volume, p_.h);
  ++counters_.geometry_updates;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::fail_state(Real t, Index i, const std::string& what) const {
  std::ostringstream m;
  m << what << " at particle " << i << " (position";
  for (int a = 0; a < Dim; ++a) m << (a ? ", " : " (") << p_.x(a, i);
  m << "))";
  if (!std::isnan(t)) m << " at t = " << t;
  throw NumericalError(m.str());
}

template <int Dim>
void SemiDiscreteOperator<Dim>::prepare_states(Real t, const Real* y) {
  const IdealGas& gas = phys_.gas;
  for (Index i = 0; i < n_; ++i) {
    State U;
    for (int v = 0; v < nvar; ++v) U[v] = y[i * nvar + v] / p_.volume[i];
    p_.U.col(i) = U;
    const auto q = Model::to_primitive(U, gas);
    if (!(q[0] > 0) || !std::isfinite(q[0])) fail_state(t, i, "non-positive or non-finite density");
    if (!(q[nvar - 1] > 0) || !std::isfinite(q[nvar - 1]))
      fail_state(t, i, "non-positive or non-finite pressure");
    prim_.col(i) = q;
  }
  if (moving_) {
    transport_velocity();
    if (volume_ratio_.size() > 0) relax_volumes();
  }
  if (scheme_.reconstruction == Reconstruction::first_order) return;

  const auto& nl = geom_.neighbors();
  const auto& sf = geom_.shape();
  const bool quad = scheme_.reconstruction == Reconstruction::quadratic;
  constexpr int nh = Dim * (Dim + 1) / 2;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i) {
    // Eq. 97/98: grad q_i = sum_j (q_j - q_i) grad N_ji
    Eigen::Matrix<Real, nvar * Dim, 1> g = Eigen::Matrix<Real, nvar * Dim, 1>::Zero();
    Eigen::Matrix<Real, nvar * nh, 1> H = Eigen::Matrix<Real, nvar * nh, 1>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Eigen::Matrix<Real, nvar, 1> dq = prim_.col(j) - prim_.col(i);
      for (int a = 0; a < Dim; ++a) g.template segment<nvar>(nvar * a) += dq * sf.grad(a, k);
      if (quad)
        for (int c = 0; c < nh; ++c) H.template segment<nvar>(nvar * c) += dq * sf.hess(c, k);
    }
    grad_.col(i) = g;
    if (quad) hess_.col(i) = H;
  }
  if (scheme_.limiter == Limiter::none) return;

  const Box<Dim>& box = geom_.box();
  using Values = Eigen::Matrix<Real, nvar, 1>;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i) {
    Values qmin = prim_.col(i), qmax = prim_.col(i);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      // Only interacting pairs: list entries inside the Verlet skin but outside both supports
      // must not change the result, or it would depend on when the list was last rebuilt.
      if (geom_.area(k).squaredNorm() == 0) continue;
      qmin = qmin.cwiseMin(prim_.col(nl.neighbor(k)));
      qmax = qmax.cwiseMax(prim_.col(nl.neighbor(k)));
    }
    const Real eps2 = venkatakrishnan_eps2(scheme_.venkat_k, std::pow(p_.volume[i], 1.0 / Dim));
    const Values qi = prim_.col(i);
    Values phi = Values::Ones();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i || geom_.area(k).squaredNorm() == 0) continue;
      const Vec<Dim> half = 0.5 * box.displacement(p_.x.col(i), p_.x.col(j));
      Values delta = Values::Zero();
      for (int a = 0; a < Dim; ++a)
        delta += grad_.col(i).template segment<nvar>(nvar * a) * half[a];
      phi = phi.cwiseMin(limiter_factor<nvar>(scheme_.limiter, qi, qmin, qmax, delta, eps2));
    }
    phi_.col(i) = phi;
  }
}

template <int Dim>
void SemiDiscreteOperator<Dim>::transport_velocity() {
  // Moving clouds only (prepare_states); on fixed clouds w_ stays zero.
  for (Index i = 0; i < n_; ++i) w_.col(i) = prim_.col(i).template segment<Dim>(1);
  if (scheme_.transport != Transport::ale || scheme_.shifting <= 0) return;
  // ALE: w = u + dw with a Fickian particle-shifting velocity (Lind et al. 2012, J. Comput.
  // Phys. 231; velocity form as in Oger et al. 2016) dw_i = -beta c_i h_i grad C_i, where
  // C_i = sum_j V_j W_ij is the particle concentration. Switched off for particles whose support
  // touches a boundary, where C is truncated by the wall and not by disorder.
  const auto& nl = geom_.neighbors();
  const auto& W = geom_.kernel();
  const Box<Dim>& box = geom_.box();
  const std::vector<char>& wall = geom_.near_wall();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i) {
    if (wall[i]) continue;
    Vec<Dim> gradC = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      gradC += p_.volume[j] *
               kernel_gradient<Dim>(W, box.displacement(p_.x.col(i), p_.x.col(j)), p_.h[i]);
    }
    const Real c = phys_.gas.sound_speed(prim_(0, i), prim_(nvar - 1, i));
    w_.col(i) -= scheme_.shifting * c * p_.h[i] * gradC;
  }
}

template <int Dim>
void SemiDiscreteOperator<Dim>::relax_volumes() {
  // Eq. 20 keeps V_i consistent with the motion (a uniform state stays uniform) but nothing ties
  // V_i to the positions: any w changes V_i and the space around i alike, so a mismatch, once
  // made by the discretisation, never decays. On the ALE vortex the ratio of V_i to the
  // particles' Voronoi volumes spread to 0.08 - 4.4 until a volume reached zero
  // (docs/verification.md). The paper's other volume, Eq. 31, partitions the domain by the
  // particle functions; with psi_i = W_i / sum_j W_j and one-point quadrature at x_i it is
  // v_i = 1 / sum_j W_ij (Hopkins 2015). Here r_i = V_i / v_i; add_advective_fluxes turns its
  // differences into interface velocities (docs/schemes.md). Supports truncated by a wall are
  // marked with r_i = 0 and take no part.
  const auto& nl = geom_.neighbors();
  const auto& W = geom_.kernel();
  const Box<Dim>& box = geom_.box();
  const std::vector<char>& wall = geom_.near_wall();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_; ++i) {
    // c_i once per particle: every pair's relaxation velocity reads it (add_advective_fluxes).
    relax_sound_[i] = phys_.gas.sound_speed(prim_(0, i), prim_(nvar - 1, i));
    if (wall[i]) {
      volume_ratio_[i] = 0;
      continue;
    }
    Real sum = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      sum += W.value(box.displacement(p_.x.col(i), p_.x.col(nl.neighbor(k))).norm(), p_.h[i]);
    volume_ratio_[i] = p_.volume[i] * sum;  // the list holds i itself, so sum > 0
  }
}

template <int Dim>
void SemiDiscreteOperator<Dim>::add_motion(Real* ydot) const {
  if (!moving_) return;
  // Eq. 16 with N_ij -> delta_ij: each particle moves with its own transport velocity.
  for (Index i = 0; i < n_; ++i)
    for (int a = 0; a < Dim; ++a) ydot[n_ * nvar + i * Dim + a] = w_(a, i);
}

template <int Dim>
void SemiDiscreteOperator<Dim>::rhs_explicit(Real t, const Real* y, Real* ydot) {
  ++counters_.rhs_explicit;
  sync_geometry(y);
  prepare_states(t, y);
  std::fill(ydot, ydot + size_, 0.0);
  add_advective_fluxes(ydot);
  add_boundary_fluxes(ydot);
  add_motion(ydot);
  if (phys_.body_force.squaredNorm() > 0) {
    // S = (0, rho f, rho f.u) (Eq. 1), integrated with one-point quadrature: V_i S_i
    for (Index i = 0; i < n_; ++i) {
      const Real m = y[i * nvar];
      for (int a = 0; a < Dim; ++a) ydot[i * nvar + 1 + a] += m * phys_.body_force[a];
      ydot[i * nvar + nvar - 1] += m * phys_.body_force.dot(prim_.col(i).template segment<Dim>(1));
    }
  }
  if (phys_.source) {
    State S;
    for (Index i = 0; i < n_; ++i) {
      phys_.source(Vec<Dim>(p_.x.col(i)), t, S.data());
      for (int v = 0; v < nvar; ++v) ydot[i * nvar + v] += p_.volume[i] * S[v];
    }
  }
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::explicit_stable_dt(Real, const Real* y) const {
  const Real dt = advective_stable_dt(y);
  if (viscous_ && treatment_ == DiffusionTreatment::explicit_)
    return std::min(dt, viscous_stable_dt(y));
  return dt;
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::advective_stable_dt(const Real* y) const {
  // Advective/acoustic CFL on the particle spacing V_i^(1/d), with the speed relative to the
  // particle's own motion.
  Real dt = std::numeric_limits<Real>::infinity();
  const IdealGas& gas = phys_.gas;
  for (Index i = 0; i < n_; ++i) {
    const Real V = moving_ ? y[n_ * (nvar + Dim) + i] : p_.volume[i];
    State U;
    for (int v = 0; v < nvar; ++v) U[v] = y[i * nvar + v] / V;
    const auto q = Model::to_primitive(U, gas);
    if (!(q[0] > 0 && q[nvar - 1] > 0)) continue;  // check_state reports it
    Vec<Dim> u = q.template segment<Dim>(1);
    if (scheme_.transport != Transport::eulerian) u -= w_.col(i);
    const Real s = u.norm() + gas.sound_speed(q[0], q[nvar - 1]);
    dt = std::min(dt, std::pow(V, 1.0 / Dim) / s);
  }
  return dt;
}

template <int Dim>
bool SemiDiscreteOperator<Dim>::after_step(Real, Real*) {
  return false;  // positions stay unwrapped in y; the geometry wraps them on every read
}

template <int Dim>
void SemiDiscreteOperator<Dim>::check_state(Real t, const Real* y) const {
  const IdealGas& gas = phys_.gas;
  for (Index i = 0; i < n_; ++i) {
    const Real V = moving_ ? y[n_ * (nvar + Dim) + i] : p_.volume[i];
    if (!(V > 0)) fail_state(t, i, "non-positive volume");
    State U;
    for (int v = 0; v < nvar; ++v) U[v] = y[i * nvar + v] / V;
    if (!U.allFinite()) fail_state(t, i, "NaN or Inf in the conserved variables");
    if (!(U[0] > 0)) fail_state(t, i, "negative density");
    if (!(Model::pressure(U, gas) > 0)) fail_state(t, i, "negative pressure");
  }
}

template class SemiDiscreteOperator<2>;

}  // namespace mlsale
