#pragma once
// Geometry of the particle discretisation: neighbour list, shape functions, effective areas
// A_ij (Eq. 81 or the FPM collocation form, Eq. 113) and MLS shape functions at boundary
// quadrature points. Built once for fixed clouds; for moving clouds rebuilt on every position
// update, with the neighbour list itself kept while the Verlet skin allows.
#include "approx/mls.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/boundary.hpp"
#include "scheme/scheme_settings.hpp"
#include "semidiscrete/area_correction.hpp"

namespace mlsale {

template <int Dim>
class Geometry {
 public:
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  Geometry(const Box<Dim>& box, const Boundary<Dim>& boundary, const SchemeSettings& s);

  // Recomputes everything that depends on positions and volumes.
  void update(const Positions& x, const Eigen::VectorXd& volume, const Eigen::VectorXd& h);

  const NeighborList<Dim>& neighbors() const { return nl_; }
  const ShapeFunctions<Dim>& shape() const { return sf_; }
  // Gradient weights of the diffusive flux's velocity and temperature gradients, per pair:
  // the scheme's g_ij, or those of MLS of degree scheme.viscous_degree when that differs.
  const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& viscous_grad() const {
    return separate_viscous_ ? vsf_.grad : sf_.grad;
  }
  const Kernel& kernel() const { return kernel_; }
  const Box<Dim>& box() const { return box_; }
  const Boundary<Dim>& boundary() const { return boundary_; }
  // A_ij for the pair stored at k.
  Vec<Dim> area(Index k) const { return area_.col(k); }
  // The areas of the diffusive pair sum: A_ij, or those of scheme.viscous_area when it differs.
  Vec<Dim> viscous_area(Index k) const {
    return separate_viscous_area_ ? varea_.col(k) : area_.col(k);
  }
  // Boundary quadrature point q: particles in its support and their N_j(x_q), grad N_j(x_q).
  Index bq_begin(Index q) const { return bq_offsets_[q]; }
  Index bq_end(Index q) const { return bq_offsets_[q + 1]; }
  Index bq_particle(Index a) const { return bq_index_[a]; }
  Real bq_value(Index a) const { return bq_value_[a]; }
  Vec<Dim> bq_grad(Index a) const { return bq_grad_.col(a); }
  // The same at the degree of the viscous gradients: the value and gradient of (u, T) that the
  // viscous wall flux reads at x_q. The flux is still spread to the particles by bq_value.
  Real bq_viscous_value(Index a) const { return separate_viscous_ ? vbq_value_[a] : bq_value_[a]; }
  Vec<Dim> bq_viscous_grad(Index a) const {
    return separate_viscous_ ? vbq_grad_.col(a) : bq_grad_.col(a);
  }

  // Particles in the support of a boundary quadrature point (their kernel sums and moments are
  // truncated by the wall), recomputed with the boundary shape functions at each update.
  const std::vector<char>& near_wall() const { return near_wall_; }

  long neighbor_builds() const { return nl_.builds(); }
  long shape_builds() const { return sf_.builds; }
  long boundary_builds() const { return boundary_builds_; }
  // scheme.area = consistent, consistent_walls(_closed) or closed: statistics of the last
  // correction.
  const AreaCorrectionStats& area_correction() const {
    return scheme_.area == AreaForm::closed ? closure_.stats() : correction_.stats();
  }
  bool separate_viscous_area() const { return separate_viscous_area_; }
  const AreaCorrectionStats& viscous_area_correction() const {
    return separate_viscous_area_ && *scheme_.viscous_area == AreaForm::closed
               ? vclosure_.stats()
               : (separate_viscous_area_ ? vcorrection_.stats() : area_correction());
  }

 private:
  // B_i = sum_q w_q N_i(x_q) n_q per particle: the zeroth moment of row i's boundary term.
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> boundary_sum(Index n) const;
  // Eq. 81 areas from the current shape functions, then the correction of `form`.
  void build_areas(AreaForm form, const Positions& x, const Eigen::VectorXd& volume,
                   Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area, AreaCorrection<Dim>& correction,
                   AreaClosure<Dim>& closure);

  Box<Dim> box_;
  Boundary<Dim> boundary_;
  SchemeSettings scheme_;
  Kernel kernel_;
  Real skin_ = 0;
  NeighborList<Dim> nl_;
  ShapeFunctions<Dim> sf_;
  bool separate_viscous_ = false;
  ShapeFunctions<Dim> vsf_;
  std::vector<Real> vbq_value_;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> vbq_grad_;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> area_;
  std::vector<Index> bq_offsets_, bq_index_;
  std::vector<char> near_wall_;
  std::vector<Real> bq_value_;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> bq_grad_;
  long boundary_builds_ = 0;
  AreaCorrection<Dim> correction_;
  AreaClosure<Dim> closure_;
  bool separate_viscous_area_ = false;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> varea_;
  AreaCorrection<Dim> vcorrection_;
  AreaClosure<Dim> vclosure_;
};

}  // namespace mlsale
