#pragma once
// The integrator method of a run and the operator's diffusion treatment, chosen together: IMEX
// integrates the diffusive fluxes implicitly (rhs_implicit, jacobian_implicit), explicit
// integration puts them into the explicit right-hand side. They must agree, so only
// choose_method() sets either.
#include "driver/driver.hpp"
#include "semidiscrete/operator.hpp"
#include "time/integrator.hpp"

namespace mlsale {

// The integrator.* keys as given (method may be auto; choose_method resolves it).
IntegratorSettings integrator_settings(const Params& p);

// Resolves integrator.method (auto: see method_choice.cpp) for a run from t0 to t_end, sets the
// operator's diffusion treatment to match, reports the choice and records it in the summary
// (`method_choice`); returns the integrator settings.
template <int Dim>
IntegratorSettings choose_method(DriverContext& ctx, SemiDiscreteOperator<Dim>& op, Real t0);

}  // namespace mlsale
