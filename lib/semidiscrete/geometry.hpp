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

// The weights of one pair sum: gradient weights g_ij (the shape functions of one MLS degree),
// the MLS shape functions of that degree at the boundary quadrature points, and the effective
// areas A_ij of one area form with the correction that produced them. Geometry holds the
// scheme's, and a second instance for the diffusive flux when scheme.viscous_degree or
// scheme.viscous_area differs from the scheme's.
template <int Dim>
struct PairWeights {
  ShapeFunctions<Dim> shape;
  std::vector<Real> bq_value;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> bq_grad;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> area;
  AreaCorrection<Dim> correction;
  AreaClosure<Dim> closure;
  // consistent_walls_conservative: the weights beta_iq that spread the viscous wall flux to the
  // particles (bq order; empty otherwise: bq_value spreads it) and the solve that set them.
  std::vector<Real> bq_spread;
  WallSpreadCorrection<Dim> spread;
  // Statistics of the last correction of `form` (closed or one of the consistent forms).
  const AreaCorrectionStats& correction_stats(AreaForm form) const {
    if (form == AreaForm::consistent_walls_conservative) return spread.stats();
    return form == AreaForm::closed ? closure.stats() : correction.stats();
  }
};

template <int Dim>
class Geometry {
 public:
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  Geometry(const Box<Dim>& box, const Boundary<Dim>& boundary, const SchemeSettings& s);

  // Recomputes everything that depends on positions and volumes.
  void update(const Positions& x, const Eigen::VectorXd& volume, const Eigen::VectorXd& h);

  const NeighborList<Dim>& neighbors() const { return nl_; }
  const ShapeFunctions<Dim>& shape() const { return w_.shape; }
  // Gradient weights of the diffusive flux's velocity and temperature gradients, per pair:
  // the scheme's g_ij, or those of MLS of degree scheme.viscous_degree when that differs.
  const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& viscous_grad() const {
    return separate_viscous_ ? vw_.shape.grad : w_.shape.grad;
  }
  const Kernel& kernel() const { return kernel_; }
  const Box<Dim>& box() const { return box_; }
  const Boundary<Dim>& boundary() const { return boundary_; }
  // A_ij for the pair stored at k.
  Vec<Dim> area(Index k) const { return w_.area.col(k); }
  // The areas of the diffusive pair sum: A_ij, or those of scheme.viscous_area when it differs.
  Vec<Dim> viscous_area(Index k) const {
    return separate_viscous_area_ ? vw_.area.col(k) : w_.area.col(k);
  }
  // Boundary quadrature point q: particles in its support and their N_j(x_q), grad N_j(x_q).
  Index bq_begin(Index q) const { return bq_offsets_[q]; }
  Index bq_end(Index q) const { return bq_offsets_[q + 1]; }
  Index bq_particle(Index a) const { return bq_index_[a]; }
  Real bq_value(Index a) const { return w_.bq_value[a]; }
  Vec<Dim> bq_grad(Index a) const { return w_.bq_grad.col(a); }
  // The same at the degree of the viscous gradients: the value and gradient of (u, T) that the
  // viscous wall flux reads at x_q. The flux is spread to the particles by bq_viscous_spread.
  Real bq_viscous_value(Index a) const {
    return separate_viscous_ ? vw_.bq_value[a] : w_.bq_value[a];
  }
  Vec<Dim> bq_viscous_grad(Index a) const {
    return separate_viscous_ ? vw_.bq_grad.col(a) : w_.bq_grad.col(a);
  }
  // The weight with which the viscous wall flux at x_q goes to the a-th particle of its
  // support: N_j(x_q) (bq_value), or beta_jq under consistent_walls_conservative diffusive
  // areas (WallSpreadCorrection).
  Real bq_viscous_spread(Index a) const {
    return separate_viscous_area_ && !vw_.bq_spread.empty() ? vw_.bq_spread[a] : w_.bq_value[a];
  }

  // Particles in the support of a boundary quadrature point (their kernel sums and moments are
  // truncated by the wall), recomputed with the boundary shape functions at each update.
  const std::vector<char>& near_wall() const { return near_wall_; }

  // Replaces the areas of every stored pair by those of the same pair in `whole`, the geometry
  // of the whole cloud this one's particles are a subset of (local_to_global[i]: i's index
  // there; ascending). MPI runs (lib/parallel): the consistent and closed corrections are
  // global solves, which a rank's truncated cloud cannot repeat. Counts as an update.
  void adopt_areas(const Geometry& whole, const std::vector<Index>& local_to_global);

  // Calls of update(): terms that cache per-pair data derived from the geometry (AdvectiveTerm's
  // pair table) rebuild it when this changes.
  long updates() const { return updates_; }
  long neighbor_builds() const { return nl_.builds(); }
  long shape_builds() const { return w_.shape.builds; }
  long boundary_builds() const { return boundary_builds_; }
  // Wall points whose viscous value and gradient stayed at scheme.viscous_degree because their
  // support was too small for the wall degree of consistent_closed (last update).
  long wall_degree_fallbacks() const { return wall_degree_fallbacks_; }
  // scheme.area = consistent, consistent_walls(_closed) or closed: statistics of the last
  // correction.
  const AreaCorrectionStats& area_correction() const { return w_.correction_stats(scheme_.area); }
  bool separate_viscous_area() const { return separate_viscous_area_; }
  const AreaCorrectionStats& viscous_area_correction() const {
    return separate_viscous_area_ ? vw_.correction_stats(*scheme_.viscous_area) : area_correction();
  }

 private:
  // MLS of `degree` at every boundary quadrature point into w.bq_value, w.bq_grad. The first
  // call (the scheme's degree) also sets the supports (bq_offsets_, bq_index_); the viscous
  // degree's must be the same (one search radius).
  void boundary_shapes(int degree, const Positions& x, bool set_supports, PairWeights<Dim>& w);
  // B_i = sum_q w_q N_i(x_q) n_q per particle: the zeroth moment of row i's boundary term.
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> boundary_sum(Index n) const;
  // Eq. 81 areas from the scheme's shape functions, then the correction of `form`, into w.
  void build_areas(AreaForm form, const Positions& x, const Eigen::VectorXd& volume,
                   PairWeights<Dim>& w);
  // consistent_conservative's second pass: closes the rows the consistent areas leave open.
  void close_defect_rows(const Positions& x, const Eigen::VectorXd& volume,
                         const std::vector<char>& constrained, PairWeights<Dim>& w);

  Box<Dim> box_;
  Boundary<Dim> boundary_;
  SchemeSettings scheme_;
  Kernel kernel_;
  Real skin_ = 0;
  NeighborList<Dim> nl_;
  std::vector<Index> bq_offsets_, bq_index_;
  std::vector<char> near_wall_;
  long boundary_builds_ = 0;
  long updates_ = 0;
  PairWeights<Dim> w_;  // the scheme's
  // MLS degree of the viscous gradients on the rows next to walls and at the wall points:
  // scheme.viscous_degree, at least 2 under consistent_closed diffusive areas (geometry.cpp).
  int wall_viscous_degree_ = 1;
  long wall_degree_fallbacks_ = 0;  // wall points left at the viscous degree (too few particles)
  // The diffusive flux's: its shape functions when separate_viscous_ (scheme.viscous_degree),
  // its areas when separate_viscous_area_ (scheme.viscous_area); otherwise unused.
  bool separate_viscous_ = false;
  bool separate_viscous_area_ = false;
  PairWeights<Dim> vw_;
};

}  // namespace mlsale
