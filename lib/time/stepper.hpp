#pragma once
// The steppers behind Integrator (private to lib/time). Integrator is a facade over one
// Stepper, which make_stepper picks from IntegratorSettings::method:
//
//   method      class        file              integrates
//   "explicit"  ErkStepper   erk_stepper.cpp   ERKStep on f_E (+ f_I)
//   "imex"      ArkStepper   ark_stepper.cpp   ARKStep, f_E explicit, f_I by Newton with a
//                                              NewtonLinearSolver (linear_solver.cpp)
//
// Both ARKODE steppers share tolerances, stop times, the step cap, statistics, failure reports
// and resets through ArkodeStepper (arkode_stepper.hpp). The steppers the next issues add
// implement this interface and get a line in make_stepper (stepper.cpp):
//   - a steady-state stepper: pseudo-transient Newton-Krylov (KINSOL, or an own pseudo-time
//     loop with SPGMR and the system's diffusion preconditioner), advance_until marching
//     pseudo-time until the residual stops falling;
//   - an acoustic-split IMEX stepper: ARKStep with the acoustic part of f_E moved into f_I,
//     which would derive from ArkodeStepper like ArkStepper does.
// This header sees no SUNDIALS type, so a stepper on another library fits the same interface.
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "ode/ode_system.hpp"
#include "time/integrator.hpp"

namespace mlsale::stepping {

class Stepper {
 public:
  virtual ~Stepper() = default;

  // The contract of Integrator::advance_until (integrator.hpp): steps until t >= soft, cuts a
  // step only to land on hard, runs check_state and after_step after every step.
  virtual Real advance_until(Real soft, Real hard) = 0;
  virtual void set_stop_flag(const volatile std::sig_atomic_t* flag) = 0;
  virtual const std::vector<Real>& state() const = 0;
  virtual Real time() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual void reset(Real t, const Real* y) = 0;
  virtual std::string describe() const = 0;
};

// Validates the settings every stepper shares, then builds the stepper for settings.method.
// ConfigError on inconsistent settings.
std::unique_ptr<Stepper> make_stepper(OdeSystem& sys, Real t0, std::vector<Real> y0,
                                      const IntegratorSettings& settings);

}  // namespace mlsale::stepping
