#pragma once
// How irregular a cloud is, measured from its positions, to choose the MLS degree (issue 25).
//
// On an irregular cloud a degree-1 MLS gradient of a quadratic field has an O(h) error that
// changes from particle to particle, and the diffusive pair sum divides it by one more h: the
// second derivative keeps an O(1) error, a floor under refinement (docs/viscous.md: Taylor–Green
// Re 100 at jitter 0.25 converges at order 0.4 with degree 1, 3.3 with degree 2). On a lattice
// the error cancels by symmetry, and on a smoothly graded cloud it varies smoothly, so that its
// pair differences are one order smaller again. What separates the cases is the part of the
// neighbourhood asymmetry that is not smooth. Per particle i, the kernel-weighted centroid offset
//   c_i = sum_j W_ij (x_j - x_i) / (h_i sum_j W_ij)
// (zero on a lattice, smooth on a graded cloud, O(jitter) on a jittered one), and its roughness
//   e_i = | c_i - sum_j W_ij c_j / sum_j W_ij |;
// the irregularity is the root mean square of e_i over the particles whose support holds no
// boundary quadrature point (walls cut the support of the others, which is not disorder).
#include <vector>

#include "approx/kernel.hpp"
#include "particles/box.hpp"

namespace mlsale {

struct CloudRegularity {
  double irregularity = 0;  // rms of e_i over the interior particles
  Index interior = 0;       // particles measured
};

template <int Dim>
CloudRegularity measure_cloud_regularity(const Box<Dim>& box,
                                         const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                         const Eigen::VectorXd& h, const Kernel& W,
                                         const std::vector<Vec<Dim>>& boundary_points);

}  // namespace mlsale
