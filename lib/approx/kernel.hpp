#pragma once
// Smoothing kernels W(r, h), normalised so that the integral over R^dim equals 1, with compact
// support r < kappa h. The kernel type is a runtime choice; evaluation is a switch on an enum
// (no virtual call in the pair loops).
#include <string>

#include "core/types.hpp"

namespace mlsale {

enum class KernelType { wendland_c2, wendland_c4, quintic_spline, gaussian };

KernelType kernel_type_from_string(const std::string& name);
std::string to_string(KernelType t);

class Kernel {
 public:
  Kernel(KernelType type, int dim);

  KernelType type() const { return type_; }
  int dim() const { return dim_; }
  // Support radius in units of h.
  Real kappa() const { return kappa_; }

  Real value(Real r, Real h) const { return norm_ * shape(r / h) / pow_h(h); }
  // dW/dr.
  Real derivative(Real r, Real h) const { return norm_ * dshape(r / h) / (pow_h(h) * h); }

  // Normalisation constant: W(r, h) = norm / h^dim * shape(r/h).
  Real normalisation() const { return norm_; }

 private:
  Real shape(Real q) const;
  Real dshape(Real q) const;
  Real pow_h(Real h) const {
    Real p = h;
    for (int k = 1; k < dim_; ++k) p *= h;
    return p;
  }

  KernelType type_;
  int dim_;
  Real kappa_;
  Real norm_;
};

// Gradient with respect to x_i of W(|x_i - x_j|, h), given d = x_j - x_i.
template <int Dim>
inline Vec<Dim> kernel_gradient(const Kernel& W, const Vec<Dim>& d, Real h) {
  const Real r = d.norm();
  if (r <= 0 || r >= W.kappa() * h) return Vec<Dim>::Zero();
  return (-W.derivative(r, h) / r) * d;
}

}  // namespace mlsale
