#include "time/stepper.hpp"

#include "core/errors.hpp"
#include "time/ark_stepper.hpp"
#include "time/arkode_stepper.hpp"
#include "time/erk_stepper.hpp"
#include "time/steady_stepper.hpp"

namespace mlsale::stepping {
namespace {

// What every stepper needs of the system, the initial state and the shared settings.
void check_common(const OdeSystem& sys, const std::vector<Real>& y0,
                  const IntegratorSettings& set) {
  const Index n = sys.size();
  if (n <= 0) throw ConfigError("integrator: the ODE system is empty");
  if (static_cast<Index>(y0.size()) != n)
    throw ConfigError("integrator: initial state has " + std::to_string(y0.size()) +
                      " entries, the system has " + std::to_string(n));
  if (!(set.rtol > 0) || !(set.atol >= 0))
    throw ConfigError("integrator: rtol must be > 0 and atol >= 0 (rtol = " + fmt(set.rtol) +
                      ", atol = " + fmt(set.atol) + ")");
  if (set.fixed_dt < 0 || set.initial_dt < 0 || !(set.cfl_safety > 0) || set.max_steps <= 0)
    throw ConfigError(
        "integrator: fixed_dt and initial_dt must be >= 0, cfl_safety and "
        "max_steps > 0");
}

}  // namespace

// The one place a method becomes a stepper: each a Stepper (stepper.hpp) and a value of
// IntegratorMethod.
std::unique_ptr<Stepper> make_stepper(OdeSystem& sys, Real t0, std::vector<Real> y0,
                                      const IntegratorSettings& set) {
  check_common(sys, y0, set);
  switch (set.method) {
    case IntegratorMethod::imex:
      return std::make_unique<ArkStepper>(sys, t0, std::move(y0), set);
    case IntegratorMethod::explicit_:
      return std::make_unique<ErkStepper>(sys, t0, std::move(y0), set);
    case IntegratorMethod::steady:
      return std::make_unique<SteadyStepper>(sys, t0, std::move(y0), set);
    case IntegratorMethod::automatic:
      break;
  }
  throw ConfigError("integrator.method = '" + to_string(set.method) +
                    "' is resolved by the driver (choose_method): an Integrator needs explicit, "
                    "imex or steady");
}

}  // namespace mlsale::stepping
