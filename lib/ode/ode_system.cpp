#include "ode/ode_system.hpp"

#include "core/errors.hpp"
#include "linalg/sparse_lu.hpp"

namespace mlsale {

void OdeSystem::rhs_implicit(Real, const Real*, Real*) {
  throw Error("OdeSystem::rhs_implicit called on a system without an implicit part");
}

const CsrMatrix& OdeSystem::jacobian_pattern() const {
  throw Error("OdeSystem::jacobian_pattern called on a system without an implicit part");
}

void OdeSystem::jacobian_implicit(Real, const Real*, CsrMatrix&) {
  throw Error("OdeSystem::jacobian_implicit called on a system without an implicit part");
}

double OdeSystem::estimated_direct_lu_nnz() const {
  SparseLu probe;
  probe.analyse(jacobian_pattern());
  return probe.estimated_lu_nnz();
}

void OdeSystem::preconditioner_setup(Real, const Real*, Real) {
  throw Error("OdeSystem::preconditioner_setup called on a system without a preconditioner");
}

void OdeSystem::preconditioner_solve(const Real*, Real*) {
  throw Error("OdeSystem::preconditioner_solve called on a system without a preconditioner");
}

const CsrMatrix& OdeSystem::steady_jacobian_pattern() const {
  throw Error("OdeSystem::steady_jacobian_pattern called on a system without a steady Jacobian");
}

void OdeSystem::steady_jacobian(const Real*, CsrMatrix&) {
  throw Error("OdeSystem::steady_jacobian called on a system without a steady Jacobian");
}

void OdeSystem::local_time_steps(const Real*, Real*) const {
  throw Error("OdeSystem::local_time_steps called on a system without a steady Jacobian");
}

}  // namespace mlsale
