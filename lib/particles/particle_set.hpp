#pragma once
// ParticleSet<Dim>: one array per field (positions, volumes, smoothing lengths, conserved
// variables, kind). Per-particle vectors are stored column-wise so a particle's data are
// contiguous, which is what the pair loops read.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "particles/box.hpp"

namespace mlsale {

enum class ParticleKind : std::int32_t { fluid = 0 };

template <int Dim>
class ParticleSet {
 public:
  static constexpr int nvar = Dim + 2;  // rho, rho u, rho E
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;
  using Conserved = Eigen::Matrix<Real, nvar, Eigen::Dynamic>;

  ParticleSet() = default;
  explicit ParticleSet(Index n) { resize(n); }

  void resize(Index n) {
    x.resize(Dim, n);
    volume.resize(n);
    h.resize(n);
    U.setZero(nvar, n);
    kind.assign(static_cast<std::size_t>(n), static_cast<std::int32_t>(ParticleKind::fluid));
  }

  Index size() const { return x.cols(); }
  Vec<Dim> position(Index i) const { return x.col(i); }

  Positions x;
  Eigen::VectorXd volume;
  Eigen::VectorXd h;
  // scheme.smoothing_length = volume on a moving cloud: h_i / V_i^(1/Dim) of the run's initial
  // cloud, which the operator keeps for the whole run. Empty: computed from h and volume here;
  // a restart sets it from the file, so the h of a restarted run are those of the first run.
  Eigen::VectorXd h_ratio;
  Conserved U;
  std::vector<std::int32_t> kind;
};

}  // namespace mlsale
