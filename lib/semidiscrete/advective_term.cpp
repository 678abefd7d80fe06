// Advective pair fluxes: - sum_j [G_ij - F_i] . A_ij (Eq. 15) or - sum_j G_ij . A_ij, and the
// volume evolution dV_i/dt = sum_j (w_ij - w_i) . A_ij (Eq. 20).
//
// With antisymmetric areas (Eq. 81, A_ji = -A_ij exactly) the Riemann flux of a pair is evaluated
// once, by the row of the smaller index, stored, and read with the opposite sign by the other
// row: G(UR, UL, -n) = -G(UL, UR, n) holds exactly that way, and each Riemann solve is done once.
// Rows are then gathered independently, so neither pass has write conflicts and the result has
// the same bits on any number of threads. Collocation areas are not antisymmetric: there each
// row solves its own pairs.
#include <cmath>

#include "riemann/low_mach.hpp"
#include "semidiscrete/operator.hpp"

namespace mlsale {

namespace {

template <int Dim, class Prim>
bool admissible(const Prim& q) {
  return q[0] > 0 && q[Dim + 1] > 0 && q.allFinite();
}

}  // namespace

template <int Dim>
void SemiDiscreteOperator<Dim>::add_advective_fluxes(Real* ydot) const {
  const auto& nl = geom_.neighbors();
  const Box<Dim>& box = geom_.box();
  const IdealGas& gas = phys_.gas;
  const bool recon = scheme_.reconstruction != Reconstruction::first_order;
  const bool quad = scheme_.reconstruction == Reconstruction::quadratic;
  const bool minus_fi = scheme_.flux == FluxForm::g_minus_fi;
  const bool low_mach = scheme_.low_mach != LowMachFix::none;
  using Prim = Eigen::Matrix<Real, nvar, 1>;

  // Extrapolates q from particle a by the offset s (midpoint minus x_a), Eq. of the
  // reconstruction in docs/riemann.md: q_a + phi_a (grad q_a . s + 1/2 s^T H_a s).
  auto extrapolate = [&](Index a, const Vec<Dim>& s) {
    Prim q = prim_.col(a);
    if (!recon) return q;
    Prim dq = Prim::Zero();
    for (int c = 0; c < Dim; ++c) dq += grad_.col(a).template segment<nvar>(nvar * c) * s[c];
    if (quad) {
      int c = 0;
      for (int x = 0; x < Dim; ++x)
        for (int y = x; y < Dim; ++y, ++c)
          dq +=
              hess_.col(a).template segment<nvar>(nvar * c) * ((x == y ? 0.5 : 1.0) * s[x] * s[y]);
    }
    return Prim(q + phi_.col(a).cwiseProduct(dq));
  };

  const bool relax = volume_ratio_.size() > 0;
  const Real kappa = scheme_.volume_relaxation;
  // w_ij of Eq. 20 and of the moving-interface flux: the mean of w_i and w_j, plus, with
  // scheme.volume_relaxation = kappa, a normal velocity that moves volume from the particle with
  // the larger r = V / v to its neighbour, dw_ij = kappa c_ij (r_j - r_i) A_ij / |A_ij|
  // (relax_volumes). It is symmetric, as w_ij must be: conservation and the preservation of
  // uniform states hold as without it, and the volume moves with its content, upwinded by the
  // Riemann solver, so a density is not changed by the relaxation itself.
  auto interface_velocity = [&](Index i, Index j, const Vec<Dim>& n) {
    Vec<Dim> wij = 0.5 * (w_.col(i) + w_.col(j));
    if (relax && volume_ratio_[i] > 0 && volume_ratio_[j] > 0) {
      const Real c = 0.5 * (relax_sound_[i] + relax_sound_[j]);
      wij += kappa * c * (volume_ratio_[j] - volume_ratio_[i]) * n;
    }
    return wij;
  };

  // |A_ij| G_ij for the pair stored at k = (i, j): the flux through the pair's face.
  auto pair_flux = [&](Index i, Index k, const Vec<Dim>& A, Real Anorm) {
    const Index j = nl.neighbor(k);
    const Vec<Dim> n = A / Anorm;
    const Vec<Dim> half = 0.5 * box.displacement(p_.x.col(i), p_.x.col(j));
    Prim qL = extrapolate(i, half), qR = extrapolate(j, Vec<Dim>(-half));
    if (!admissible<Dim>(qL) || !admissible<Dim>(qR)) {  // positivity fallback: first order
      qL = prim_.col(i);
      qR = prim_.col(j);
    }
    const Vec<Dim> wij = interface_velocity(i, j, n);
    if (low_mach) thornber_correct<Dim>(qL, qR, gas);  // riemann/low_mach.hpp
    return State(Anorm * numerical_flux<Dim>(riemann_, Model::to_conserved(qL, gas),
                                             Model::to_conserved(qR, gas), n, wij, gas));
  };
  const bool halve = scheme_.area != AreaForm::collocation;
  if (halve) {
    if (pair_aflux_.cols() != nl.pairs()) pair_aflux_.resize(nvar, nl.pairs());
#pragma omp parallel for schedule(dynamic, 64)
    for (Index i = 0; i < n_; ++i)
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        if (nl.neighbor(k) <= i) continue;
        const Vec<Dim> A = geom_.area(k);
        const Real Anorm = A.norm();
        if (Anorm > 0)
          pair_aflux_.col(k) = pair_flux(i, k, A, Anorm);
        else
          pair_aflux_.col(k).setZero();
      }
  }

#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n_; ++i) {
    State rhs = State::Zero();
    Real dV = 0;
    const Vec<Dim> wi = w_.col(i);
    const State Ui = p_.U.col(i);
    Vec<Dim> A_sum = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = geom_.area(k);
      const Real Anorm = A.norm();
      if (!(Anorm > 0)) continue;
      if (!halve)
        rhs -= pair_flux(i, k, A, Anorm);
      else if (j > i)
        rhs -= pair_aflux_.col(k);
      else
        rhs += pair_aflux_.col(nl.reverse(k));
      A_sum += A;
      if (moving_) dV += (interface_velocity(i, j, A / Anorm) - wi).dot(A);
    }
    if (minus_fi) {
      // + sum_j F_w(U_i) . A_ij = F_w(U_i) . (sum_j A_ij): F_w is linear in the area vector.
      const Real An = A_sum.norm();
      if (An > 0) rhs += An * Model::ale_flux(Ui, Vec<Dim>(A_sum / An), wi, gas);
    }
    for (int v = 0; v < nvar; ++v) ydot[i * nvar + v] += rhs[v];
    if (moving_) ydot[n_ * (nvar + Dim) + i] += dV;
  }
}

template void SemiDiscreteOperator<2>::add_advective_fluxes(Real*) const;

}  // namespace mlsale
