#pragma once
// Probes: MLS interpolation of particle fields at arbitrary points (centreline profiles,
// stream-function grids), with the same kernel and degree as the shape functions of a run.
#include <vector>

#include "approx/kernel.hpp"
#include "core/types.hpp"
#include "particles/box.hpp"

namespace mlsale {

// values: m x n (m fields at each of the n particles at positions x with smoothing lengths h).
// Returns m x points.size(): sum_j N_j(x_q) values_j, with N the MLS shape functions of the given
// degree built from the particles inside the kernel support around each point (support radius
// kappa * h_probe, h_probe = the largest particle h). Throws GeometryError naming the point when
// its support holds too few particles for the basis (a point outside the cloud, say).
template <int Dim>
Eigen::MatrixXd interpolate_at(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                               const Eigen::VectorXd& h, const Box<Dim>& box, const Kernel& W,
                               int degree, const Eigen::MatrixXd& values,
                               const std::vector<Vec<Dim>>& points);

// As interpolate_at, with the MLS gradients too: grad (m * Dim) x points.size(), row v * Dim + d
// holding d(field v)/dx_d. h_points: the smoothing length at each point (empty: the largest h).
template <int Dim>
void interpolate_with_gradient_at(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                  const Eigen::VectorXd& h, const Box<Dim>& box, const Kernel& W,
                                  int degree, const Eigen::MatrixXd& values,
                                  const std::vector<Vec<Dim>>& points,
                                  const std::vector<Real>& h_points, Eigen::MatrixXd& value,
                                  Eigen::MatrixXd& grad);

}  // namespace mlsale
