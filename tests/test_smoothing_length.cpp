// scheme.smoothing_length = volume (docs/schemes.md, "Sod with moving particles"): on a moving
// cloud h_i = (h_i / V_i^(1/d))|_(t=0) V_i^(1/d) at every geometry update, and the neighbour list
// is rebuilt when h grows by more than its Verlet skin covers.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

// A 16^2 periodic cloud, jittered by 0.2, its smoothing lengths graded by +-10 % (so the ratio
// h_i / V_i^(1/2) is not one number), with u = (0.5 sin 2 pi x, 0): the cloud stretches where
// cos 2 pi x > 0 and is compressed elsewhere.
ParticleSet<2> stretching_cloud() {
  ParticleSet<2> p = testing::unit_cloud<2>(16, 0.2, true, 1.3);
  const IdealGas gas;
  for (Index i = 0; i < p.size(); ++i) {
    p.h[i] *= 1 + 0.1 * std::sin(7.0 * static_cast<Real>(i));
    const Vec<2> u(0.5 * std::sin(2 * M_PI * p.x(0, i)), 0);
    p.U.col(i) = Model::to_conserved(Model::primitive(1.0, u, 10.0), gas);
  }
  return p;
}

// Forward Euler steps of the Lagrangian operator to t = 0.1.
std::vector<Real> advance(SemiDiscreteOperator<2>& op) {
  std::vector<Real> y = op.initial_state(), f(y.size());
  Real t = 0;
  while (t < 0.1) {
    const Real dt = std::min(0.3 * op.explicit_stable_dt(t, y.data()), 0.1 - t);
    op.rhs_explicit(t, y.data(), f.data());
    for (std::size_t k = 0; k < y.size(); ++k) y[k] += dt * f[k];
    t += dt;
  }
  return y;
}

SchemeSettings lagrangian(SmoothingLength h) {
  SchemeSettings s = scheme_preset("mls-sph-ale");
  s.transport = Transport::lagrangian;
  s.area = AreaForm::closed;
  s.smoothing_length = h;
  return s;
}

// The stretching cloud advanced to t = 0.1 by the Lagrangian mls-sph-ale operator.
struct StretchedRun {
  ParticleSet<2> p0 = stretching_cloud();
  Box<2> box = testing::unit_box<2>(true);
  SemiDiscreteOperator<2> op;
  std::vector<Real> y;
  explicit StretchedRun(SmoothingLength h)
      : op(p0, box, Boundary<2>{}, lagrangian(h), {IdealGas()}), y(advance(op)) {}
};

}  // namespace

TEST_CASE("smoothing_length = volume: h follows V^(1/2) on a stretched Lagrangian cloud",
          "[smoothing_length]") {
  StretchedRun run(SmoothingLength::volume);
  const ParticleSet<2>& p0 = run.p0;
  const Box<2>& box = run.box;
  SemiDiscreteOperator<2>& op = run.op;
  const std::vector<Real>& y = run.y;
  const ParticleSet<2> p = op.particles_of(y.data());
  Real vmin = 1e300, vmax = 0, err = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const Real g = p.volume[i] / p0.volume[i];
    vmin = std::min(vmin, g);
    vmax = std::max(vmax, g);
    err = std::max(err, std::abs(p.h[i] / (p0.h[i] * std::sqrt(g)) - 1));
  }
  INFO("V/V0 in [" << vmin << ", " << vmax << "], largest |h / (h0 sqrt(V/V0)) - 1| " << err);
  CHECK(vmax > 1.1);  // the cloud did stretch ...
  CHECK(vmin < 0.9);  // ... and compress
  CHECK(err < 1e-13);

  // The geometry of the last update used these h (particles_of gives the h of its state), and
  // its list holds every pair with |r_ij| < kappa max(h_i, h_j).
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.1, y.data(), f.data());
  const NeighborList<2>& nl = op.geometry().neighbors();
  const Real kappa = op.geometry().kernel().kappa();
  long missing = 0;
  for (Index i = 0; i < p.size(); ++i)
    for (Index j = 0; j < p.size(); ++j) {
      const Real r = box.displacement(p.x.col(i), p.x.col(j)).norm();
      if (r >= kappa * std::max(p.h[i], p.h[j])) continue;
      bool found = false;
      for (Index k = nl.begin(i); k < nl.end(i); ++k) found = found || nl.neighbor(k) == j;
      missing += !found;
    }
  CHECK(missing == 0);
}

TEST_CASE("smoothing_length = fixed keeps every h, and fixed clouds ignore the setting",
          "[smoothing_length]") {
  StretchedRun run(SmoothingLength::fixed);
  const ParticleSet<2>& p0 = run.p0;
  CHECK((run.op.particles_of(run.y.data()).h.array() == p0.h.array()).all());

  SchemeSettings eul = scheme_preset("mls-sph-ale");
  eul.smoothing_length = SmoothingLength::volume;
  SemiDiscreteOperator<2> fixed(p0, run.box, Boundary<2>{}, eul, {IdealGas()});
  std::vector<Real> yf = fixed.initial_state();
  CHECK((fixed.particles_of(yf.data()).h.array() == p0.h.array()).all());
}

TEST_CASE("the neighbour list is rebuilt when h grows past what the skin covers",
          "[smoothing_length][neighbors]") {
  const ParticleSet<2> p = testing::unit_cloud<2>(12, 0.0, true, 1.3);
  const Box<2> box = testing::unit_box<2>(true);
  const Real kappa = 2, skin = 0.1 * p.h.maxCoeff();
  NeighborList<2> nl;
  nl.build(box, p.x, p.h, kappa, skin);
  Eigen::VectorXd h = p.h;
  CHECK_FALSE(nl.needs_rebuild(p.x, h));
  // Growth within the skin (kappa dh < skin), positions unchanged: every pair is still covered.
  h[5] += 0.9 * skin / kappa;
  CHECK_FALSE(nl.needs_rebuild(p.x, h));
  // The same growth with a displacement that uses the rest of the skin: not covered any more.
  ParticleSet<2>::Positions x = p.x;
  x(0, 9) += 0.1 * skin;
  CHECK(nl.needs_rebuild(x, h));
  CHECK_FALSE(nl.needs_rebuild(x));  // the position test alone would have kept the list
  // Growth beyond the skin, no motion: a pair at kappa h_5 < r < kappa h_5(new) is missing.
  h[5] = p.h[5] + 2 * skin / kappa;
  CHECK(nl.needs_rebuild(p.x, h));
  // Shrinking h never needs a rebuild.
  h = 0.8 * p.h;
  CHECK_FALSE(nl.needs_rebuild(p.x, h));
  // After a rebuild with the grown h, every pair inside kappa max(h_i, h_j) is listed.
  h = p.h;
  h[5] *= 1.5;
  nl.build(box, p.x, h, kappa, skin);
  for (Index j = 0; j < p.size(); ++j) {
    const Real r = box.displacement(p.x.col(5), p.x.col(j)).norm();
    if (r >= kappa * h[5]) continue;
    bool found = false;
    for (Index k = nl.begin(5); k < nl.end(5); ++k) found = found || nl.neighbor(k) == j;
    CHECK(found);
  }
}
