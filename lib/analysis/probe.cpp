#include "analysis/probe.hpp"

#include "approx/mls.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mlsale {

template <int Dim>
void interpolate_with_gradient_at(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                  const Eigen::VectorXd& h, const Box<Dim>& box, const Kernel& W,
                                  int degree, const Eigen::MatrixXd& values,
                                  const std::vector<Vec<Dim>>& points,
                                  const std::vector<Real>& h_points, Eigen::MatrixXd& value,
                                  Eigen::MatrixXd& grad) {
  NeighborList<Dim> nl;
  nl.build(box, x, h, W.kappa(), 0.0);
  const Index m = values.rows(), np = static_cast<Index>(points.size());
  value = Eigen::MatrixXd::Zero(m, np);
  grad = Eigen::MatrixXd::Zero(m * Dim, np);
  PointShape<Dim> ps;
  for (Index q = 0; q < np; ++q) {
    const Real hq = h_points.empty() ? h.maxCoeff() : h_points[static_cast<std::size_t>(q)];
    mls_at_point<Dim>(points[static_cast<std::size_t>(q)], hq, x, nl, W, degree, 1e-13, ps);
    for (std::size_t a = 0; a < ps.index.size(); ++a)
      for (Index v = 0; v < m; ++v) {
        const Real f = values(v, ps.index[a]);
        value(v, q) += ps.value[a] * f;
        for (int d = 0; d < Dim; ++d) grad(v * Dim + d, q) += ps.grad[a][d] * f;
      }
  }
}

// Values only: the same shape functions (the gradients cost a few flops more per neighbour).
template <int Dim>
Eigen::MatrixXd interpolate_at(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                               const Eigen::VectorXd& h, const Box<Dim>& box, const Kernel& W,
                               int degree, const Eigen::MatrixXd& values,
                               const std::vector<Vec<Dim>>& points) {
  Eigen::MatrixXd value, grad;
  interpolate_with_gradient_at<Dim>(x, h, box, W, degree, values, points, {}, value, grad);
  return value;
}

#define MLSALE_INSTANTIATE(D)                                                               \
  template void interpolate_with_gradient_at<D>(                                            \
      const Eigen::Matrix<Real, D, Eigen::Dynamic>&, const Eigen::VectorXd&, const Box<D>&, \
      const Kernel&, int, const Eigen::MatrixXd&, const std::vector<Vec<D>>&,               \
      const std::vector<Real>&, Eigen::MatrixXd&, Eigen::MatrixXd&);                        \
  template Eigen::MatrixXd interpolate_at<D>(                                               \
      const Eigen::Matrix<Real, D, Eigen::Dynamic>&, const Eigen::VectorXd&, const Box<D>&, \
      const Kernel&, int, const Eigen::MatrixXd&, const std::vector<Vec<D>>&);
MLSALE_INSTANTIATE(2)
MLSALE_INSTANTIATE(3)
#undef MLSALE_INSTANTIATE

}  // namespace mlsale
