#include "analysis/probe.hpp"

#include "approx/mls.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mlsale {

template <int Dim>
Eigen::MatrixXd interpolate_at(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                               const Eigen::VectorXd& h, const Box<Dim>& box, const Kernel& W,
                               int degree, const Eigen::MatrixXd& values,
                               const std::vector<Vec<Dim>>& points) {
  NeighborList<Dim> nl;
  nl.build(box, x, h, W.kappa(), 0.0);
  const Real hp = h.maxCoeff();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(values.rows(), static_cast<Index>(points.size()));
  PointShape<Dim> ps;
  for (std::size_t q = 0; q < points.size(); ++q) {
    mls_at_point<Dim>(points[q], hp, x, nl, W, degree, 1e-13, ps);
    for (std::size_t a = 0; a < ps.index.size(); ++a)
      out.col(static_cast<Index>(q)) += ps.value[a] * values.col(ps.index[a]);
  }
  return out;
}

template Eigen::MatrixXd interpolate_at<2>(const Eigen::Matrix<Real, 2, Eigen::Dynamic>&,
                                           const Eigen::VectorXd&, const Box<2>&, const Kernel&,
                                           int, const Eigen::MatrixXd&, const std::vector<Vec<2>>&);

}  // namespace mlsale
