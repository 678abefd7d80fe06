// flow: a flow described by its case file alone (issue 22, item 2, first part), no C++ needed.
// The domain is a box; each side is a no-slip wall (isothermal at the reference temperature or
// adiabatic), a slip wall, an inflow, an outflow or a far field, or the box is periodic in that
// direction. Velocities on the sides and the initial state are expressions of x and y (muParser:
// + - * / ^, sin, cos, exp, sqrt, tanh, ..., the constant pi), with the reference
// values U (= 1), rho0 (= 1), p0 = rho0 U^2 / (gamma Ma^2), T0 and L (domain.reference_length).
// Re = U L / nu and Mach = U / c0 (keys re, mach, prandtl). `resolution` particles across L.
// The lid-driven cavity as such a case (cases/flow/cavity.toml) gives the cavity driver's state
// bit for bit (tests: flow_cavity_sameness); cases/flow/ holds more (docs/flow.md).
//   flow --case cases/flow/shear_layer.toml --out out --plot
// Bodies inside the box, probes and forces are not in this first part (issue 22).
#include <muParser.h>

#include <array>
#include <cmath>
#include <memory>

#include "core/errors.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

namespace {

const std::array<const char*, 4> side_names{"left", "right", "bottom", "top"};  // FlowCase::sides

// One expression of x and y with the case's constants; a parse error names its key.
class Expression {
 public:
  Expression(const Params& p, const std::string& key, const std::map<std::string, Real>& constants)
      : key_(key), text_(p.get_string(key)), parser_(std::make_unique<mu::Parser>()) {
    try {
      parser_->DefineVar("x", &x_);
      parser_->DefineVar("y", &y_);
      parser_->DefineConst("pi", M_PI);
      for (const auto& [name, value] : constants) parser_->DefineConst(name, value);
      parser_->SetExpr(text_);
      parser_->Eval();  // parses, and finds unknown names
      constant_ = parser_->GetUsedVar().empty();
    } catch (const mu::Parser::exception_type& e) {
      throw ConfigError(key_ + " = \"" + text_ + "\": " + e.GetMsg() +
                        " (variables x, y; constants U, rho0, p0, T0, L, pi)");
    }
  }
  Real operator()(const Vec<2>& x) const {
    x_ = x[0];
    y_ = x[1];
    const Real v = parser_->Eval();
    if (!std::isfinite(v))
      throw ConfigError(key_ + " = \"" + text_ + "\" is not finite at (" + std::to_string(x[0]) +
                        ", " + std::to_string(x[1]) + ")");
    return v;
  }
  bool constant() const { return constant_; }

 private:
  std::string key_, text_;
  std::unique_ptr<mu::Parser> parser_;
  mutable double x_ = 0, y_ = 0;
  bool constant_ = true;
};

BoundaryType side_type(const std::string& name) {
  if (name == "no_slip" || name == "no_slip_adiabatic") return BoundaryType::no_slip_wall;
  if (name == "slip") return BoundaryType::slip_wall;
  if (name == "inflow") return BoundaryType::inflow;
  if (name == "outflow") return BoundaryType::outflow;
  return BoundaryType::far_field;
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "flow";
  spec.description = "a flow in a box described by its case file: sides, fluid, initial state";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 32, 1.0);
    declare_flow_physics_parameters(p, {100.0, "Reynolds number U L / nu (U = 1, L below)", 1e-3,
                                        1e6, 0.1, "Mach number U / c0", 1e-3, 0.9});
    declare_steady_parameters(p, 0.0, 0.5);
    p.declare_real("domain.x_min", 0.0, "box: lower x");
    p.declare_real("domain.x_max", 1.0, "box: upper x");
    p.declare_real("domain.y_min", 0.0, "box: lower y");
    p.declare_real("domain.y_max", 1.0, "box: upper y");
    p.declare_bool("domain.periodic_x", false, "periodic in x (left and right are not used)");
    p.declare_bool("domain.periodic_y", false, "periodic in y (bottom and top are not used)");
    p.declare_real("domain.reference_length", 1.0,
                   "L: Re = U L / nu, and `resolution` particles across L", 1e-12, 1e12);
    for (const char* s : side_names) {
      const std::string k = std::string("boundary.") + s;
      p.declare_string(k + ".type", "no_slip",
                       std::string("condition on the ") + s +
                           " side: no-slip wall at T0, no-slip adiabatic wall, slip wall, "
                           "inflow (density and velocity), outflow (pressure p0), far field "
                           "(the reference state moving with the side velocity)",
                       {"no_slip", "no_slip_adiabatic", "slip", "inflow", "outflow", "far_field"});
      p.declare_string(k + ".u", "0", std::string("x velocity on the ") + s + " side, f(x, y)");
      p.declare_string(k + ".v", "0", std::string("y velocity on the ") + s + " side, f(x, y)");
    }
    p.declare_string("initial.density", "rho0", "initial density, f(x, y)");
    p.declare_string("initial.u", "0", "initial x velocity, f(x, y)");
    p.declare_string("initial.v", "0", "initial y velocity, f(x, y)");
    p.declare_string("initial.pressure", "p0", "initial pressure, f(x, y)");
    p.declare_string("exact.u", "", "exact x velocity at t_end, f(x, y) (empty: none)");
    p.declare_string("exact.v", "0", "exact y velocity at t_end, f(x, y), with exact.u");
    p.declare_real("check.velocity_rel", 0.0,
                   "--check with exact.u: largest relative L2 velocity error (0: not checked)", 0.0,
                   1e3);
  };
  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    const Real L = p.get_real("domain.reference_length");
    const ReferenceFlow flow = reference_flow_from_parameters(p, 1.0, L);
    const Real p0 = flow.pressure(), T0 = flow.temperature();
    const std::map<std::string, Real> constants{
        {"U", 1.0}, {"rho0", 1.0}, {"p0", p0}, {"T0", T0}, {"L", L}};

    FlowCase<2> fc;
    fc.box.lo = Vec<2>(p.get_real("domain.x_min"), p.get_real("domain.y_min"));
    fc.box.hi = Vec<2>(p.get_real("domain.x_max"), p.get_real("domain.y_max"));
    for (int k = 0; k < 2; ++k)
      if (!(fc.box.hi[k] > fc.box.lo[k]))
        throw ConfigError(std::string("domain: ") + "xy"[k] + "_max must exceed " + "xy"[k] +
                          "_min");
    fc.box.periodic = {p.get_bool("domain.periodic_x"), p.get_bool("domain.periodic_y")};
    fc.reference_length = L;
    fc.physics = flow.physics<2>();  // rho0 = 1

    // Sides: the condition, and its velocity; one varying along the side goes through
    // wall_velocity (evaluated at each quadrature point).
    std::array<std::shared_ptr<Expression>, 8> side_velocity;
    bool varying = false;
    for (int s = 0; s < 4; ++s) {
      const std::string k = std::string("boundary.") + side_names[s];
      if (fc.box.periodic[s / 2]) continue;
      BoundaryCondition<2>& bc = fc.sides[s];
      const std::string name = p.get_string(k + ".type");
      bc.type = side_type(name);
      bc.temperature = name == "no_slip_adiabatic" ? 0.0 : T0;
      bc.density = 1.0;
      bc.pressure = p0;
      for (int a = 0; a < 2; ++a) {
        auto e = std::make_shared<Expression>(p, k + (a ? ".v" : ".u"), constants);
        const Vec<2> mid = 0.5 * (fc.box.lo + fc.box.hi);
        bc.velocity[a] = (*e)(mid);
        varying = varying || !e->constant();
        side_velocity[2 * s + a] = e;
      }
    }
    if (varying)
      fc.wall_velocity = [side_velocity](const Vec<2>& x, int side) {
        return Vec<2>((*side_velocity[2 * side])(x), (*side_velocity[2 * side + 1])(x));
      };

    const auto rho = std::make_shared<Expression>(p, "initial.density", constants);
    const auto u = std::make_shared<Expression>(p, "initial.u", constants);
    const auto v = std::make_shared<Expression>(p, "initial.v", constants);
    const auto pre = std::make_shared<Expression>(p, "initial.pressure", constants);
    fc.initial = [=](const Vec<2>& x) {
      const Real r = (*rho)(x), q = (*pre)(x);
      if (!(r > 0 && q > 0))
        throw ConfigError("initial.density and initial.pressure must be positive; at (" +
                          std::to_string(x[0]) + ", " + std::to_string(x[1]) + ") they are " +
                          std::to_string(r) + " and " + std::to_string(q));
      return Euler<2>::primitive(r, Vec<2>((*u)(x), (*v)(x)), q);
    };
    // An exact velocity (a steady one: it is compared at t_end); its density and pressure are
    // the reference ones, so only the velocity error means anything.
    if (!p.get_string("exact.u").empty()) {
      const auto eu = std::make_shared<Expression>(p, "exact.u", constants);
      const auto ev = std::make_shared<Expression>(p, "exact.v", constants);
      fc.exact = [=](const Vec<2>& x, Real) {
        return Euler<2>::primitive(1.0, Vec<2>((*eu)(x), (*ev)(x)), p0);
      };
    }
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    // --check: the run completed, reached its steady state when one was asked for, and is within
    // check.velocity_rel of exact.u, exact.v when those are given.
    const bool wants_steady = p.get_real("steady.tolerance") > 0 || r.steady_solve;
    if (wants_steady && !r.steady)
      ctx.report() << "check: steady state not reached (see the report above)\n";
    bool ok = !wants_steady || r.steady;
    if (fc.exact && p.get_real("check.velocity_rel") > 0)
      ok = check_relative_velocity_error<2>(ctx, fc, r) && ok;
    return ok;
  };
  return run_driver(argc, argv, spec);
}
