#pragma once
// Preconditioned conjugate gradients for symmetric positive (semi-)definite operators given as
// callables on Eigen matrices: the area corrections keep their multipliers one column per
// particle, so the "vector" is a matrix and the inner product is the sum of the entrywise
// product. The caller names the system in its own error message; this only reports.
#include <Eigen/Core>

namespace mlsale {

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;  // |b - A x| / |b| at exit
  bool converged = false;
};

// Solves A x = b from the x given, until |b - A x| <= tolerance |b|. apply(p, Ap) and
// precondition(r, z) write their second argument. Stops early (converged = false) after
// max_iterations or when r . z is no longer positive (an indefinite operator or preconditioner).
template <class Field, class Apply, class Precondition>
PcgResult pcg(const Apply& apply, const Precondition& precondition, const Field& b, Field& x,
              double tolerance, int max_iterations) {
  PcgResult out;
  const double bnorm = b.norm();
  Field Ap, res, z, p;
  apply(x, Ap);
  res = b - Ap;
  precondition(res, z);
  p = z;
  double rz = res.cwiseProduct(z).sum();
  while (res.norm() > tolerance * bnorm) {
    if (out.iterations >= max_iterations || !(rz > 0)) {
      out.relative_residual = res.norm() / bnorm;
      return out;
    }
    apply(p, Ap);
    const double alpha = rz / p.cwiseProduct(Ap).sum();
    x += alpha * p;
    res -= alpha * Ap;
    precondition(res, z);
    const double rz_new = res.cwiseProduct(z).sum();
    p = z + (rz_new / rz) * p;
    rz = rz_new;
    ++out.iterations;
  }
  out.relative_residual = bnorm > 0 ? res.norm() / bnorm : 0;
  out.converged = true;
  return out;
}

}  // namespace mlsale
