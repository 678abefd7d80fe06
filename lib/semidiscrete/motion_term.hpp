#pragma once
// MotionTerm: the particle motion and the volume evolution of moving clouds.
//   Eq. 16 (N_ij -> delta_ij): dx_i/dt = w_i, with w = u (Lagrangian) or u plus a Fickian
//          particle-shifting velocity (ALE, scheme.shifting);
//   Eq. 20: dV_i/dt = sum_j (w_ij - w_i) . A_ij - sum_q w_q N_i(x_q) w_i . n_q (boundary at
//          rest), with the interface velocity w_ij of the moving-interface flux, which
//          scheme.volume_relaxation extends by a normal relaxation velocity.
// On fixed clouds w = 0 and the term writes nothing.
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class MotionTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  MotionTerm(const SchemeSettings& s, Index n);

  // Transport velocities (and the relaxation's volume ratios) of the current state; moving
  // clouds only.
  void update(const TermContext<Dim>& c);
  const Positions& velocities() const { return w_; }

  // w_ij of Eq. 20 and of the moving-interface flux: the mean of w_i and w_j, plus, with
  // scheme.volume_relaxation = kappa, a normal velocity that moves volume from the particle with
  // the larger r = V / v to its neighbour, dw_ij = kappa c_ij (r_j - r_i) A_ij / |A_ij|
  // (relax_volumes). It is symmetric, as w_ij must be: conservation and the preservation of
  // uniform states hold as without it, and the volume moves with its content, upwinded by the
  // Riemann solver, so a density is not changed by the relaxation itself.
  Vec<Dim> interface_velocity(Index i, Index j, const Vec<Dim>& n) const {
    Vec<Dim> wij = 0.5 * (w_.col(i) + w_.col(j));
    if (relax_ && volume_ratio_[i] > 0 && volume_ratio_[j] > 0) {
      const Real c = 0.5 * (relax_sound_[i] + relax_sound_[j]);
      wij += kappa_ * c * (volume_ratio_[j] - volume_ratio_[i]) * n;
    }
    return wij;
  }

  // dx_i/dt (Eq. 16) and dV_i/dt (Eq. 20, pair sum then boundary term) into ydot.
  void add(const TermContext<Dim>& c, Real* ydot) const;

  // Throws GeometryError naming the first particle of x that lies beyond a wall of the box (a
  // bounded side), and that wall. A particle outside has no boundary term of its own and
  // truncated supports that Eq. 13 does not describe; before this check such a run failed later
  // with an unrelated message (a singular B_V outside the Sod tube, docs/schemes.md).
  static void check_inside(const Box<Dim>& box, const Positions& x);

 private:
  void transport_velocity(const TermContext<Dim>& c);
  // scheme.volume_relaxation: volume_ratio_ from the current positions and volumes, and the
  // sound speeds its interface velocities read.
  void relax_volumes(const TermContext<Dim>& c);

  bool relax_ = false;
  Real kappa_ = 0;
  Positions w_;                   // transport velocities
  Eigen::VectorXd volume_ratio_;  // scheme.volume_relaxation: V_i sum_j W_ij (0 near walls)
  Eigen::VectorXd relax_sound_;   // scheme.volume_relaxation: c_i of the current state
};

}  // namespace mlsale
