// SemiDiscreteOperator (operator.hpp): the state's assembly and the dispatch to the terms.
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
    : layout_(initial.size(), scheme.transport != Transport::eulerian),
      scheme_(scheme),
      phys_(physics),
      p_(initial),
      geom_(box, boundary, geometry_settings(scheme, physics.viscous())),
      motion_(scheme, initial.size()),
      advective_(scheme, initial.size()),
      boundary_(scheme) {
  scheme_.validate();
  prim_.resize(nvar, layout_.n);
  geom_.update(p_.x, p_.volume, p_.h);
  ++counters_.geometry_updates;
  phys_.validate();
  if (phys_.viscous()) diffusive_.emplace(geom_, layout_.n);
}

template <int Dim>
const OperatorCounters& SemiDiscreteOperator<Dim>::counters() const {
  counters_.pattern_builds = diffusive_ ? diffusive_->pattern_builds() : 0;
  return counters_;
}

template <int Dim>
std::vector<Real> SemiDiscreteOperator<Dim>::initial_state() const {
  const StateLayout<Dim>& L = layout_;
  std::vector<Real> y(static_cast<std::size_t>(L.size()));
  for (Index i = 0; i < L.n; ++i) {
    for (int v = 0; v < nvar; ++v) y[L.conserved(i, v)] = p_.volume[i] * p_.U(v, i);
    if (L.moving) {
      for (int a = 0; a < Dim; ++a) y[L.position(i, a)] = p_.x(a, i);
      y[L.volume(i)] = p_.volume[i];
    }
  }
  return y;
}

template <int Dim>
ParticleSet<Dim> SemiDiscreteOperator<Dim>::particles_of(const Real* y) const {
  const StateLayout<Dim>& L = layout_;
  ParticleSet<Dim> out = p_;
  for (Index i = 0; i < L.n; ++i) {
    if (L.moving) {
      Vec<Dim> x;
      for (int a = 0; a < Dim; ++a) x[a] = y[L.position(i, a)];
      out.x.col(i) = geom_.box().wrap(x);
      out.volume[i] = y[L.volume(i)];
    }
    for (int v = 0; v < nvar; ++v) out.U(v, i) = y[L.conserved(i, v)] / out.volume[i];
  }
  return out;
}

template <int Dim>
typename SemiDiscreteOperator<Dim>::State SemiDiscreteOperator<Dim>::totals(const Real* y) const {
  State s = State::Zero();
  for (Index i = 0; i < layout_.n; ++i)
    for (int v = 0; v < nvar; ++v) s[v] += y[layout_.conserved(i, v)];
  return s;
}

template <int Dim>
void SemiDiscreteOperator<Dim>::sync_geometry(const Real* y) {
  const StateLayout<Dim>& L = layout_;
  if (!L.moving) return;
  // f_E and f_I of one state (method = explicit sums them) share one geometry update.
  const Real* motion = y + L.positions_begin();
  const std::size_t nm = static_cast<std::size_t>(L.size() - L.positions_begin());
  if (synced_.size() == nm && std::equal(motion, motion + nm, synced_.begin())) return;
  synced_.assign(motion, motion + nm);
  for (Index i = 0; i < L.n; ++i) {
    Vec<Dim> x;
    for (int a = 0; a < Dim; ++a) x[a] = y[L.position(i, a)];
    p_.x.col(i) = geom_.box().wrap(x);
    p_.volume[i] = y[L.volume(i)];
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
  for (Index i = 0; i < layout_.n; ++i) {
    State U;
    for (int v = 0; v < nvar; ++v) U[v] = y[layout_.conserved(i, v)] / p_.volume[i];
    p_.U.col(i) = U;
    const auto q = Model::to_primitive(U, gas);
    if (!(q[0] > 0) || !std::isfinite(q[0])) fail_state(t, i, "non-positive or non-finite density");
    if (!(q[nvar - 1] > 0) || !std::isfinite(q[nvar - 1]))
      fail_state(t, i, "non-positive or non-finite pressure");
    prim_.col(i) = q;
  }
  if (layout_.moving) motion_.update(context());
  advective_.reconstruct(context());
}

template <int Dim>
void SemiDiscreteOperator<Dim>::rhs_explicit(Real t, const Real* y, Real* ydot) {
  ++counters_.rhs_explicit;
  sync_geometry(y);
  prepare_states(t, y);
  std::fill(ydot, ydot + layout_.size(), 0.0);
  const TermContext<Dim> c = context();
  advective_.add(c, motion_, ydot);
  boundary_.add(c, ydot);
  motion_.add(c, ydot);
  source_.add(c, t, y, ydot);
}

template <int Dim>
void SemiDiscreteOperator<Dim>::rhs_implicit(Real, const Real* y, Real* ydot) {
  ++counters_.rhs_implicit;
  std::fill(ydot, ydot + layout_.size(), 0.0);
  if (!diffusive_) return;
  sync_geometry(y);
  const TermContext<Dim> c = context();
  diffusive_->prepare(c, y);
  diffusive_->add(c, ydot);
}

template <int Dim>
const CsrMatrix& SemiDiscreteOperator<Dim>::jacobian_pattern() const {
  if (!diffusive_) throw Error("jacobian_pattern: the operator has no implicit part (mu = 0)");
  return diffusive_->pattern(context());
}

template <int Dim>
double SemiDiscreteOperator<Dim>::estimated_direct_lu_nnz() const {
  if (!diffusive_) throw Error("estimated_direct_lu_nnz: the operator has no implicit part");
  return diffusive_->estimated_direct_lu_nnz(context());
}

template <int Dim>
void SemiDiscreteOperator<Dim>::jacobian_implicit(Real, const Real* y, CsrMatrix& J) {
  if (!diffusive_) throw Error("jacobian_implicit: the operator has no implicit part (mu = 0)");
  if (layout_.moving) throw Error("jacobian_implicit: not available on a moving cloud");
  ++counters_.jacobian_evals;
  diffusive_->jacobian(context(), y, J);
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::implicit_spectral_radius(const Real* y, int iterations) {
  if (!diffusive_) return 0;
  CsrMatrix J;
  jacobian_implicit(0.0, y, J);
  return power_iteration_radius(J, iterations);
}

template <int Dim>
void SemiDiscreteOperator<Dim>::preconditioner_setup(Real, const Real* y, Real gamma) {
  if (!diffusive_) throw Error("preconditioner_setup: the operator has no implicit part (mu = 0)");
  if (layout_.moving) sync_geometry(y);
  preconditioner_.setup(context(), y, gamma);
}

template <int Dim>
void SemiDiscreteOperator<Dim>::preconditioner_solve(const Real* r, Real* z) {
  preconditioner_.solve(layout_, r, z);
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::viscous_stable_dt(const Real* y) const {
  if (!diffusive_) return std::numeric_limits<Real>::infinity();
  return diffusive_->stable_dt(context(), y);
}

template <int Dim>
Real SemiDiscreteOperator<Dim>::explicit_stable_dt(Real, const Real* y) const {
  const Real dt = advective_stable_dt(y);
  if (diffusive_ && treatment_ == DiffusionTreatment::explicit_)
    return std::min(dt, viscous_stable_dt(y));
  return dt;
}

template <int Dim>
bool SemiDiscreteOperator<Dim>::after_step(Real, Real*) {
  return false;  // positions stay unwrapped in y; the geometry wraps them on every read
}

template <int Dim>
void SemiDiscreteOperator<Dim>::check_state(Real t, const Real* y) const {
  const IdealGas& gas = phys_.gas;
  const StateLayout<Dim>& L = layout_;
  for (Index i = 0; i < L.n; ++i) {
    const Real V = L.moving ? y[L.volume(i)] : p_.volume[i];
    if (!(V > 0)) fail_state(t, i, "non-positive volume");
    State U;
    for (int v = 0; v < nvar; ++v) U[v] = y[L.conserved(i, v)] / V;
    if (!U.allFinite()) fail_state(t, i, "NaN or Inf in the conserved variables");
    if (!(U[0] > 0)) fail_state(t, i, "negative density");
    if (!(Model::pressure(U, gas) > 0)) fail_state(t, i, "negative pressure");
  }
}

template class SemiDiscreteOperator<2>;
template class SemiDiscreteOperator<3>;

}  // namespace mlsale
