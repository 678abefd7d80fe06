#include "particles/generators.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

template <int Dim>
ParticleSet<Dim> make_lattice(const LatticeSpec<Dim>& spec) {
  if (!(spec.jitter >= 0.0 && spec.jitter < 0.5)) {
    std::ostringstream m;
    m << "jitter = " << spec.jitter << " is outside the allowed range [0, 0.5)";
    throw ConfigError(m.str());
  }
  if (!(spec.h_over_dx > 0.0)) throw ConfigError("h_over_dx must be positive");
  Index total = 1;
  Vec<Dim> dx;
  const Vec<Dim> L = spec.box.length();
  for (int k = 0; k < Dim; ++k) {
    if (spec.n[k] < 1) throw ConfigError("lattice needs at least one particle per direction");
    if (!(L[k] > 0.0)) throw ConfigError("box has non-positive length");
    dx[k] = L[k] / static_cast<Real>(spec.n[k]);
    total *= spec.n[k];
  }
  ParticleSet<Dim> p(total);
  Real cell_volume = 1.0;
  for (int k = 0; k < Dim; ++k) cell_volume *= dx[k];
  const Real h = spec.h_over_dx * dx.maxCoeff();

  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  std::array<Index, Dim> idx{};
  for (Index a = 0; a < total; ++a) {
    Index rem = a;
    for (int k = 0; k < Dim; ++k) {
      idx[k] = rem % spec.n[k];
      rem /= spec.n[k];
    }
    Vec<Dim> x;
    for (int k = 0; k < Dim; ++k) {
      x[k] = spec.box.lo[k] + (static_cast<Real>(idx[k]) + 0.5) * dx[k];
      if (spec.jitter > 0.0) x[k] += spec.jitter * dx[k] * u(rng);
      if (!spec.box.periodic[k]) {
        // reflect into the box; with jitter < 0.5 a single reflection suffices
        if (x[k] < spec.box.lo[k]) x[k] = 2 * spec.box.lo[k] - x[k];
        if (x[k] > spec.box.hi[k]) x[k] = 2 * spec.box.hi[k] - x[k];
      }
    }
    p.x.col(a) = spec.box.wrap(x);
    p.volume[a] = cell_volume;
    p.h[a] = h;
  }
  return p;
}

template <int Dim>
LatticeSpec<Dim> lattice_with_resolution(const Box<Dim>& box, Index resolution, Real h_over_dx,
                                         Real jitter, std::uint64_t seed) {
  if (resolution < 1) throw ConfigError("resolution must be at least 1");
  LatticeSpec<Dim> s;
  s.box = box;
  const Vec<Dim> L = box.length();
  const Real dx = L.minCoeff() / static_cast<Real>(resolution);
  for (int k = 0; k < Dim; ++k)
    s.n[k] = std::max<Index>(1, static_cast<Index>(std::llround(L[k] / dx)));
  s.h_over_dx = h_over_dx;
  s.jitter = jitter;
  s.seed = seed;
  return s;
}

template ParticleSet<1> make_lattice(const LatticeSpec<1>&);
template ParticleSet<2> make_lattice(const LatticeSpec<2>&);
template ParticleSet<3> make_lattice(const LatticeSpec<3>&);
template LatticeSpec<1> lattice_with_resolution(const Box<1>&, Index, Real, Real, std::uint64_t);
template LatticeSpec<2> lattice_with_resolution(const Box<2>&, Index, Real, Real, std::uint64_t);
template LatticeSpec<3> lattice_with_resolution(const Box<3>&, Index, Real, Real, std::uint64_t);

}  // namespace mlsale
