#pragma once
// Moving Least Squares shape functions and the gradient strategies of the scheme presets.
//
// MLS (degree p, basis centred at the evaluation point c and scaled by h for conditioning):
//   N_j(x) = p((x-c)/h)^T M(x)^{-1} p_j w_j(x),  M(x) = sum_k w_k(x) p_k p_k^T,
//   p_j = p((x_j-c)/h), w_j(x) = W(|x - x_j|, h).
// The gradient is the full derivative of N_j (derivatives of the weights and of M included),
// evaluated at x = c, so sum_j N_j = 1 and sum_j grad N_j = 0 hold to round-off (partition of
// unity and of nullity, Eq. 34) and polynomials up to degree p are reproduced exactly.
//
// Per pair (i, j) the library stores g_ij = "grad N_ji" = grad N_j(x_i) of the paper's
// notation (Eq. 81, 84). Gradient strategies (design §5):
//   mls                  full MLS derivative, degree p >= 1
//   shepard              MLS with p = 0: the FVPM particle functions (Eq. 66)
//   kernel               V_j grad_i W_ij (Eq. 84): SPH-ALE
//   renormalized_kernel  (B_V)_i V_j grad_i W_ij with B_V from Eq. 99 (Eq. 102): Gizmo-MFV
// The gradient of a field is always formed as sum_j (phi_j - phi_i) g_ij (Eq. 97/98), which
// is identical to sum_j phi_j g_ij for MLS and makes the kernel strategies exact for constants.
#include <string>
#include <vector>

#include "approx/kernel.hpp"
#include "core/types.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mlsale {

enum class GradientStrategy { mls, shepard, kernel, renormalized_kernel };

GradientStrategy gradient_strategy_from_string(const std::string& name);
std::string to_string(GradientStrategy g);

struct ApproxSettings {
  KernelType kernel = KernelType::wendland_c4;
  int degree = 1;  // MLS polynomial degree 0..3 (shepard forces 0)
  GradientStrategy gradient = GradientStrategy::mls;
  bool hessian = false;    // diffuse second derivatives (needs degree >= 2)
  Real min_rcond = 1e-13;  // moment matrices with a smaller reciprocal condition are rejected
};

// Number of monomials of total degree <= p in dim dimensions.
int basis_size(int dim, int degree);

// Shape-function data for every entry of a NeighborList (self included).
template <int Dim>
struct ShapeFunctions {
  static constexpr int nhess = Dim * (Dim + 1) / 2;  // xx, xy, yy (2D); xx, xy, xz, yy, yz, zz
  Eigen::VectorXd value;                             // N_j(x_i) at entry k = (i, j)
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> grad;     // g_ij
  Eigen::Matrix<Real, nhess, Eigen::Dynamic> hess;   // diffuse Hessian weights (optional)
  long builds = 0;
};

// Computes N and g for all pairs. Throws GeometryError naming the particle index, its position
// and neighbour count when the support holds too few neighbours for the basis or the moment
// matrix is singular.
template <int Dim>
void compute_shape_functions(const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                             const Eigen::VectorXd& volume, const Eigen::VectorXd& h,
                             const NeighborList<Dim>& nl, const Kernel& W, const ApproxSettings& s,
                             ShapeFunctions<Dim>& out);

// MLS shape functions at an arbitrary point (boundary quadrature, probes).
template <int Dim>
struct PointShape {
  std::vector<Index> index;
  std::vector<Real> value;
  std::vector<Vec<Dim>> grad;
};

template <int Dim>
void mls_at_point(const Vec<Dim>& point, Real h, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                  const NeighborList<Dim>& nl, const Kernel& W, int degree, Real min_rcond,
                  PointShape<Dim>& out);

}  // namespace mlsale
