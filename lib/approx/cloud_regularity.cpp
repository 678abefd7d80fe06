#include "approx/cloud_regularity.hpp"

#include <cmath>

#include "neighbors/neighbor_list.hpp"

namespace mlsale {

template <int Dim>
CloudRegularity measure_cloud_regularity(const Box<Dim>& box,
                                         const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                         const Eigen::VectorXd& h, const Kernel& W,
                                         const std::vector<Vec<Dim>>& boundary_points) {
  CloudRegularity out;
  const Index n = static_cast<Index>(x.cols());
  if (n == 0) return out;
  NeighborList<Dim> nl;
  nl.build(box, x, h, W.kappa(), 0.0);

  // Rows whose support holds a boundary point: cut by a wall, not disordered.
  std::vector<char> interior(static_cast<std::size_t>(n), 1);
  for (const Vec<Dim>& p : boundary_points)
    nl.cells().for_each_candidate(p, [&](Index j) {
      if (box.displacement(x.col(j), p).norm() < W.kappa() * h[j]) interior[j] = 0;
    });

  Eigen::Matrix<Real, Dim, Eigen::Dynamic> c(Dim, n);
  for (Index i = 0; i < n; ++i) {
    Vec<Dim> m = Vec<Dim>::Zero();
    Real s = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Vec<Dim> d = box.displacement(x.col(i), x.col(nl.neighbor(k)));
      const Real w = W.value(d.norm(), h[i]);
      m += w * d;
      s += w;
    }
    c.col(i) = m / (h[i] * s);
  }
  double sum = 0;
  for (Index i = 0; i < n; ++i) {
    if (!interior[i]) continue;
    Vec<Dim> m = Vec<Dim>::Zero();
    Real s = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      const Real w = W.value(box.displacement(x.col(i), x.col(j)).norm(), h[i]);
      m += w * c.col(j);
      s += w;
    }
    sum += (c.col(i) - m / s).squaredNorm();
    ++out.interior;
  }
  if (out.interior > 0) out.irregularity = std::sqrt(sum / static_cast<double>(out.interior));
  return out;
}

template CloudRegularity measure_cloud_regularity<2>(const Box<2>&,
                                                     const Eigen::Matrix<Real, 2, Eigen::Dynamic>&,
                                                     const Eigen::VectorXd&, const Kernel&,
                                                     const std::vector<Vec<2>>&);
template CloudRegularity measure_cloud_regularity<3>(const Box<3>&,
                                                     const Eigen::Matrix<Real, 3, Eigen::Dynamic>&,
                                                     const Eigen::VectorXd&, const Kernel&,
                                                     const std::vector<Vec<3>>&);

}  // namespace mlsale
