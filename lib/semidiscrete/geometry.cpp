// Geometry (geometry.hpp): neighbours, shape functions, boundary quadrature shapes and the
// effective areas of Eq. 81/113 with their corrections (area_correction.hpp).
#include "semidiscrete/geometry.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace mlsale {

namespace {
// consistent_closed areas make the diffusive pair sum exact for linear fluxes on every row, so
// the compact flux is exact for a quadratic velocity (the Poiseuille parabola) where the
// gradients are. Degree-1 MLS gradients are that on symmetric supports (lattice interiors), not
// on the supports the walls truncate: those rows, and the wall points, get degree 2.
// consistent_walls_conservative makes the wall band's first moments exact the same way (with
// its own spreading weights), so it takes degree 2 there too, where the cloud has no-slip walls.
template <int Dim>
bool has_no_slip(const Boundary<Dim>& b) {
  for (Index q = 0; q < b.size(); ++q)
    if (b.conditions[b.condition[q]].type == BoundaryType::no_slip_wall) return true;
  return false;
}
template <int Dim>
int wall_viscous_degree(const SchemeSettings& s, const Boundary<Dim>& b) {
  const AreaForm form = s.viscous_area.value_or(s.area);
  const int v = s.effective_viscous_degree();
  const bool walls_exact = form == AreaForm::consistent_closed ||
                           (form == AreaForm::consistent_walls_conservative && has_no_slip(b));
  return walls_exact && s.approx.gradient == GradientStrategy::mls ? std::max(2, v) : v;
}
// Without no-slip points consistent_walls_conservative is consistent_conservative: no second
// area set then (periodic and slip-walled clouds keep the scheme's areas bit for bit).
template <int Dim>
bool needs_viscous_area_set(const SchemeSettings& s, const Boundary<Dim>& b) {
  if (!s.viscous_area || *s.viscous_area == s.area) return false;
  return !(*s.viscous_area == AreaForm::consistent_walls_conservative &&
           s.area == AreaForm::consistent_conservative && !has_no_slip(b));
}
}  // namespace

template <int Dim>
Geometry<Dim>::Geometry(const Box<Dim>& box, const Boundary<Dim>& boundary, const SchemeSettings& s)
    : box_(box),
      boundary_(boundary),
      scheme_(s),
      kernel_(s.approx.kernel, Dim),
      wall_viscous_degree_(wall_viscous_degree(s, boundary)),
      separate_viscous_(s.approx.gradient == GradientStrategy::mls &&
                        (s.effective_viscous_degree() != s.approx.degree ||
                         wall_viscous_degree_ != s.approx.degree)),
      separate_viscous_area_(needs_viscous_area_set(s, boundary)) {}

template <int Dim>
void Geometry<Dim>::update(const Positions& x, const Eigen::VectorXd& volume,
                           const Eigen::VectorXd& h) {
  ++updates_;
  const bool moving = scheme_.transport != Transport::eulerian;
  // With h following the volume the list is rebuilt at every update: the cell size (kappa max h
  // + skin) would otherwise depend on when the list was last built, and with it the order of the
  // particles in each boundary point's support (mls_at_point), so a restarted run would differ
  // from the uninterrupted one in the last bits.
  const bool volume_h = moving && scheme_.smoothing_length == SmoothingLength::volume;
  if (nl_.builds() == 0 || volume_h || nl_.needs_rebuild(x, h)) {
    skin_ = moving ? scheme_.skin_factor * h.maxCoeff() : 0.0;
    nl_.build(box_, x, h, kernel_.kappa(), skin_);
  }
  compute_shape_functions<Dim>(x, volume, h, nl_, kernel_, scheme_.approx, w_.shape);
  ApproxSettings va = scheme_.approx;
  va.hessian = false;
  if (separate_viscous_) {
    va.degree = wall_viscous_degree_;
    compute_shape_functions<Dim>(x, volume, h, nl_, kernel_, va, vw_.shape);
  }

  // Boundary quadrature: MLS at each point with the degree of the scheme's gradient (Shepard for
  // the kernel strategies), so sum_j N_j(x_q) = 1 on truncated supports.
  const int degree = scheme_.approx.gradient == GradientStrategy::mls ? scheme_.approx.degree : 0;
  boundary_shapes(degree, x, true, w_);
  wall_degree_fallbacks_ = 0;
  if (separate_viscous_) boundary_shapes(wall_viscous_degree_, x, false, vw_);
  if (boundary_.size() > 0) ++boundary_builds_;
  near_wall_.assign(static_cast<std::size_t>(x.cols()), 0);
  for (Index i : bq_index_) near_wall_[static_cast<std::size_t>(i)] = 1;
  if (separate_viscous_ && wall_viscous_degree_ != scheme_.effective_viscous_degree()) {
    // The wall rows keep the wall degree; every other row takes the viscous degree's weights.
    ShapeFunctions<Dim> inner;
    const ShapeFunctions<Dim>* src = &w_.shape;
    if (scheme_.effective_viscous_degree() != scheme_.approx.degree) {
      va.degree = scheme_.effective_viscous_degree();
      compute_shape_functions<Dim>(x, volume, h, nl_, kernel_, va, inner);
      src = &inner;
    }
    for (Index i = 0; i < x.cols(); ++i)
      if (!near_wall_[static_cast<std::size_t>(i)])
        for (Index k = nl_.begin(i); k < nl_.end(i); ++k) vw_.shape.grad.col(k) = src->grad.col(k);
  }

  build_areas(scheme_.area, x, volume, w_);
  if (separate_viscous_area_) build_areas(*scheme_.viscous_area, x, volume, vw_);
}

template <int Dim>
void Geometry<Dim>::boundary_shapes(int degree, const Positions& x, bool set_supports,
                                    PairWeights<Dim>& w) {
  const Index nq = boundary_.size();
  if (set_supports) {
    bq_offsets_.assign(static_cast<std::size_t>(nq + 1), 0);
    bq_index_.clear();
  }
  w.bq_value.clear();
  std::vector<Vec<Dim>> grads;
  PointShape<Dim> ps;
  for (Index q = 0; q < nq; ++q) {
    try {
      mls_at_point<Dim>(boundary_.point[q], boundary_.h[q], x, nl_, kernel_, degree,
                        scheme_.approx.min_rcond, ps);
    } catch (const GeometryError&) {
      // The wall degree that consistent_closed adds on its own (not one the user asked for in
      // scheme.viscous_degree) falls back to the viscous degree where a corner point has too
      // few particles for it (degree 2 needs six; jittered corners at h = 1.3 dx can have five).
      if (set_supports || degree == scheme_.effective_viscous_degree()) throw;
      mls_at_point<Dim>(boundary_.point[q], boundary_.h[q], x, nl_, kernel_,
                        scheme_.effective_viscous_degree(), scheme_.approx.min_rcond, ps);
      ++wall_degree_fallbacks_;
    }
    if (set_supports) {
      bq_index_.insert(bq_index_.end(), ps.index.begin(), ps.index.end());
      bq_offsets_[q + 1] = static_cast<Index>(bq_index_.size());
    } else if (static_cast<Index>(ps.index.size()) != bq_offsets_[q + 1] - bq_offsets_[q]) {
      throw Error("Geometry: viscous boundary support differs from the scheme's");
    }
    w.bq_value.insert(w.bq_value.end(), ps.value.begin(), ps.value.end());
    grads.insert(grads.end(), ps.grad.begin(), ps.grad.end());
  }
  w.bq_grad.resize(Dim, static_cast<Index>(grads.size()));
  for (std::size_t a = 0; a < grads.size(); ++a) w.bq_grad.col(static_cast<Index>(a)) = grads[a];
}

template <int Dim>
Eigen::Matrix<Real, Dim, Eigen::Dynamic> Geometry<Dim>::boundary_sum(Index n) const {
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> bsum =
      Eigen::Matrix<Real, Dim, Eigen::Dynamic>::Zero(Dim, n);
  for (Index q = 0; q < boundary_.size(); ++q)
    for (Index a = bq_offsets_[q]; a < bq_offsets_[q + 1]; ++a)
      bsum.col(bq_index_[a]) += boundary_.weight[q] * w_.bq_value[a] * boundary_.normal[q];
  return bsum;
}

template <int Dim>
void Geometry<Dim>::build_areas(AreaForm form, const Positions& x, const Eigen::VectorXd& volume,
                                PairWeights<Dim>& w) {
  Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area = w.area;
  const auto& sf = w_.shape;  // Eq. 81 from the scheme's shape functions, for either instance
  const Index nq = boundary_.size();
  const Index n = x.cols();
  area.resize(Dim, nl_.pairs());
  const bool collocation = form == AreaForm::collocation;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    for (Index k = nl_.begin(i); k < nl_.end(i); ++k) {
      const Index j = nl_.neighbor(k);
      if (collocation)
        area.col(k) = 2 * volume[i] * sf.grad.col(k);  // Eq. 113 times V_i
      else
        area.col(k) = volume[i] * sf.grad.col(k) - volume[j] * sf.grad.col(nl_.reverse(k));
    }
  }

  const bool spread = form == AreaForm::consistent_walls_conservative;
  const bool interior_only =
      form == AreaForm::consistent || form == AreaForm::consistent_conservative || spread;
  if (interior_only || form == AreaForm::consistent_walls ||
      form == AreaForm::consistent_walls_closed || form == AreaForm::consistent_closed) {
    std::vector<char> constrained(static_cast<std::size_t>(n), 1);
    if (interior_only)  // rows in the support of a boundary point stay free
      for (Index i = 0; i < n; ++i) constrained[static_cast<std::size_t>(i)] = !near_wall_[i];
    Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic> bmom;
    std::vector<char> closed;
    Eigen::Matrix<Real, Dim, Eigen::Dynamic> bsum;
    if (!interior_only && nq > 0) {
      // consistent_walls: those rows carry the boundary term of Eq. 13,
      // sum_q w_q N_i(x_q) (G_b - F_i) . n_q, in their first moment, and are made exact too:
      //   sum_j A_ij r_ij^T + 2 sum_q w_q N_i(x_q) n_q (x_q - x_i)^T = 2 V_i I.
      bmom.setZero(Dim * Dim, n);
      for (Index q = 0; q < nq; ++q)
        for (Index a = bq_offsets_[q]; a < bq_offsets_[q + 1]; ++a) {
          const Index i = bq_index_[a];
          const Eigen::Matrix<Real, Dim, Dim> m =
              boundary_.weight[q] * w_.bq_value[a] * boundary_.normal[q] *
              box_.displacement(x.col(i), boundary_.point[q]).transpose();
          bmom.col(i) += Eigen::Map<const Eigen::Matrix<Real, Dim * Dim, 1>>(m.data());
        }
    }
    if (form == AreaForm::consistent_walls_closed && nq > 0) {
      // The wall rows also close, sum_j A_ij + sum_q w_q N_i(x_q) n_q = 0, so that the -F_i of
      // G_ij - F_i cancels against the boundary term there (conservation through the walls).
      closed = near_wall_;
      bsum = boundary_sum(n);
    }
    if (form == AreaForm::consistent_closed) {
      // Every row closes as well: then sum_i F_i . (sum_j A_ij + B_i) = 0 for any state, the
      // pair sum with G_ij - F_i is conservative, and the diffusive part adds exactly the
      // boundary fluxes sum_q w_q D_b . n_q (adiabatic walls: the wall work).
      closed.assign(static_cast<std::size_t>(n), 1);
      if (nq > 0) bsum = boundary_sum(n);
    }
    w.correction.apply(nl_, box_, x, volume, constrained, bmom, area, closed, bsum);
    if ((form == AreaForm::consistent_conservative || spread) && nq > 0)
      close_defect_rows(x, volume, constrained, w);
    w.bq_spread.clear();
    if (spread && nq > 0) {
      // consistent_walls_conservative: the wall band's first moments made exact and its rows
      // closed, with the viscous wall flux's spreading weights as unknowns beside the areas
      w.bq_spread = w_.bq_value;
      w.spread.apply(nl_, box_, x, volume, boundary_, bq_offsets_, bq_index_, constrained, area,
                     w.bq_spread);
    }
  } else if (form == AreaForm::closed) {
    w.closure.apply(nl_, volume,
                    nq > 0 ? boundary_sum(n) : Eigen::Matrix<Real, Dim, Eigen::Dynamic>(), area);
  }
}

// consistent_conservative, after the consistent correction: with G_ij - F_i (Eq. 15) the totals
// of the right-hand side are the wall fluxes minus sum_i F_i . c_i, c_i = sum_j A_ij + B_i, so
// every row with c_i != 0 leaks (the cavity lost sum_i rho_i u_i . c_i of mass,
// docs/schemes.md). Those rows are the ones the walls cut, the rows near them that the
// consistent correction opens (on a lattice the rest close by symmetry, to round-off; on the
// unit tests' 16^2 box every row ends up marked), and every row of an irregular cloud. They and
// one layer of neighbours are closed by the smallest change
// on the pairs among them, the first moment staying exact where `consistent` made it so
// (AreaCorrection::close_rows); the wall rows' first moments stay free as under `consistent`, so
// the two conditions need no discrete divergence theorem (unlike consistent_closed). A fully
// periodic cloud (no boundary points) keeps consistent's areas: closing every row there would
// be consistent_closed, which does not converge on jittered periodic clouds.
template <int Dim>
void Geometry<Dim>::close_defect_rows(const Positions& x, const Eigen::VectorXd& volume,
                                      const std::vector<char>& constrained, PairWeights<Dim>& w) {
  const Index n = x.cols();
  const Eigen::Matrix<Real, Dim, Eigen::Dynamic> bsum = boundary_sum(n);
  Real amax = 0;
  for (Index k = 0; k < w.area.cols(); ++k) amax = std::max(amax, w.area.col(k).norm());
  // Round-off of a closed row is a few 1e-16 amax; the threshold leaves at most 1e-13 amax per
  // row unclosed.
  const Real tol = 1e-13 * amax;
  std::vector<char> defect(static_cast<std::size_t>(n), 0), rows;
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> c = bsum.col(i);
    for (Index k = nl_.begin(i); k < nl_.end(i); ++k) c += w.area.col(k);
    defect[i] = c.norm() > tol;
  }
  rows = defect;
  for (Index i = 0; i < n; ++i)
    if (defect[i])
      for (Index k = nl_.begin(i); k < nl_.end(i); ++k) rows[nl_.neighbor(k)] = 1;
  if (std::none_of(rows.begin(), rows.end(), [](char c) { return c != 0; })) return;
  w.correction.close_rows(nl_, box_, x, volume, constrained, rows, bsum, w.area);
}

template <int Dim>
void Geometry<Dim>::adopt_areas(const Geometry& whole, const std::vector<Index>& local_to_global) {
  if (separate_viscous_area_ != whole.separate_viscous_area_)
    throw Error("Geometry::adopt_areas: the two geometries differ in their viscous areas");
  const NeighborList<Dim>& g = whole.nl_;
  for (Index i = 0; i < nl_.size(); ++i) {
    const Index gi = local_to_global[static_cast<std::size_t>(i)];
    const auto row = g.indices().begin();
    for (Index k = nl_.begin(i); k < nl_.end(i); ++k) {
      const Index gj = local_to_global[static_cast<std::size_t>(nl_.neighbor(k))];
      // Rows are sorted (neighbor_list.hpp), and every local pair is a pair of the whole cloud.
      const auto it = std::lower_bound(row + g.begin(gi), row + g.end(gi), gj);
      if (it == row + g.end(gi) || *it != gj)
        throw Error("Geometry::adopt_areas: a pair of this cloud is missing from the whole one");
      const Index gk = static_cast<Index>(it - row);
      w_.area.col(k) = whole.w_.area.col(gk);
      if (separate_viscous_area_) vw_.area.col(k) = whole.vw_.area.col(gk);
    }
  }
  ++updates_;
}

template class Geometry<2>;
template class Geometry<3>;

}  // namespace mlsale
