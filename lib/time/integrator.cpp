// Integrator is a facade over one Stepper (stepper.hpp), chosen by make_stepper from
// IntegratorSettings::method; the SUNDIALS code lives in the stepper files of lib/time.
#include "time/integrator.hpp"

#include "time/stepper.hpp"

namespace mlsale {

struct Integrator::Impl {
  std::unique_ptr<stepping::Stepper> stepper;
};

Integrator::Integrator(OdeSystem& sys, Real t0, std::vector<Real> y0,
                       const IntegratorSettings& settings)
    : impl_(
          std::make_unique<Impl>(Impl{stepping::make_stepper(sys, t0, std::move(y0), settings)})) {}

Integrator::~Integrator() = default;

Real Integrator::advance_to(Real tout) { return impl_->stepper->advance_until(tout, tout); }

Real Integrator::advance_until(Real soft, Real hard) {
  return impl_->stepper->advance_until(soft, hard);
}

void Integrator::set_stop_flag(const volatile std::sig_atomic_t* flag) {
  impl_->stepper->set_stop_flag(flag);
}

const std::vector<Real>& Integrator::state() const { return impl_->stepper->state(); }
Real Integrator::time() const { return impl_->stepper->time(); }
IntegratorStats Integrator::stats() const { return impl_->stepper->stats(); }
void Integrator::reset(Real t, const Real* y) { impl_->stepper->reset(t, y); }
std::string Integrator::describe() const { return impl_->stepper->describe(); }
const SteadyReport* Integrator::steady_report() const { return impl_->stepper->steady_report(); }

}  // namespace mlsale
