#include "driver/initial_state.hpp"

#include <iostream>

#include "analysis/probe.hpp"
#include "approx/kernel.hpp"
#include "core/errors.hpp"
#include "io/snapshot.hpp"
#include "particles/generators.hpp"

namespace mlsale {

namespace {

// Index into FlowCase::sides of the side that carries boundary point q (its outward normal).
template <int Dim>
int side_of(const Boundary<Dim>& b, Index q) {
  for (int k = 0; k < Dim; ++k) {
    if (b.normal[q][k] < -0.5) return 2 * k;
    if (b.normal[q][k] > 0.5) return 2 * k + 1;
  }
  return 0;
}

// Grid sequencing: the primitive variables of the last complete snapshot of `path`, MLS-
// interpolated (the scheme's kernel, degree >= 1) onto `cloud`, replace its initial state.
template <int Dim>
void interpolate_initial_state(const std::string& path, const Box<Dim>& box,
                               const SchemeSettings& scheme, const IdealGas& gas,
                               ParticleSet<Dim>& cloud, std::ostream& out) {
  const SnapshotReader r(path);
  if (r.dim() != Dim)
    throw ConfigError("initial_from: " + path + " is " + std::to_string(r.dim()) + "-D");
  if (r.count() == 0) throw IoError("initial_from: " + path + " has no complete snapshot");
  const std::size_t k = r.count() - 1;
  const Field pos = r.read_field(k, "position"), h = r.read_field(k, "smoothing_length");
  const Field rho = r.read_field(k, "density"), vel = r.read_field(k, "velocity"),
              pre = r.read_field(k, "pressure");
  const Index m = static_cast<Index>(pos.rows());
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> xs(Dim, m);
  Eigen::VectorXd hs(m);
  Eigen::MatrixXd values(Dim + 2, m);
  for (Index j = 0; j < m; ++j) {
    for (int a = 0; a < Dim; ++a) {
      xs(a, j) = pos.data[j * Dim + a];
      values(1 + a, j) = vel.data[j * Dim + a];
    }
    hs[j] = h.data[j];
    values(0, j) = rho.data[j];
    values(Dim + 1, j) = pre.data[j];
  }
  std::vector<Vec<Dim>> targets;
  for (Index i = 0; i < cloud.size(); ++i) targets.emplace_back(cloud.x.col(i));
  const Kernel W(scheme.approx.kernel, Dim);
  const Eigen::MatrixXd q =
      interpolate_at<Dim>(xs, hs, box, W, std::max(1, scheme.approx.degree), values, targets);
  for (Index i = 0; i < cloud.size(); ++i) {
    const typename Euler<Dim>::Primitive qi = q.col(i);
    if (!(qi[0] > 0 && qi[Dim + 1] > 0)) {
      std::string at;
      for (int a = 0; a < Dim; ++a) at += (a ? ", " : "") + std::to_string(cloud.x(a, i));
      throw NumericalError("initial_from: interpolated density or pressure not positive at (" + at +
                           ")");
    }
    cloud.U.col(i) = Euler<Dim>::to_conserved(qi, gas);
  }
  out << "initial state interpolated from " << path << " (snapshot " << k << ", t = " << r.time(k)
      << ", " << m << " particles)\n";
}

template <int Dim>
Boundary<Dim> case_boundary(const FlowCase<Dim>& fc, const ParticleSet<Dim>& cloud, Real dx) {
  Boundary<Dim> boundary;
  if (fc.make_boundary) {
    boundary = fc.make_boundary(cloud);
  } else if constexpr (Dim >= 2) {
    // The box's non-periodic faces (planar-face quadrature in 3D, segments in 2D).
    boundary = make_box_boundary(fc.box, dx, cloud.h[0], fc.sides);
    if (fc.wall_velocity)
      for (Index q = 0; q < boundary.size(); ++q)
        boundary.velocity.push_back(fc.wall_velocity(boundary.point[q], side_of(boundary, q)));
    if (fc.add_boundary) fc.add_boundary(cloud, boundary);
  } else {
    for (int k = 0; k < Dim; ++k)
      if (!fc.box.periodic[k])
        throw ConfigError("a " + std::to_string(Dim) +
                          "D box with non-periodic sides needs the case's make_boundary (box "
                          "walls exist in 2D and 3D)");
  }
  return boundary;
}

// The scheme for this cloud (SchemeSettings::for_cloud), for viscous flows. The boundary is only
// needed to leave out the rows whose support a wall cuts; it is built again with the final h by the
// caller.
template <int Dim>
SchemeSettings adapt_to_cloud(const DriverContext& ctx, const FlowCase<Dim>& fc,
                              const SchemeSettings& scheme, InitialCloud<Dim>& ic, Real dx,
                              bool restart) {
  // Inviscid flows are second order on jittered clouds at degree 1 already (docs/verification.md):
  // the floor is in the viscous fluxes.
  if (scheme.for_cloud(1e300).approx.degree == scheme.approx.degree || !fc.physics.viscous())
    return scheme;
  const Boundary<Dim> walls = case_boundary(fc, ic.cloud, dx);
  ic.regularity = measure_cloud_regularity<Dim>(fc.box, ic.cloud.x, ic.cloud.h,
                                                Kernel(scheme.approx.kernel, Dim), walls.point);
  const SchemeSettings s = scheme.for_cloud(ic.regularity.irregularity);
  ctx.report() << "cloud irregularity " << ic.regularity.irregularity << " over "
               << ic.regularity.interior << " interior particles"
               << (s.approx.degree != scheme.approx.degree ? " > " : " <= ")
               << scheme.irregularity_limit << ": MLS degree ";
  // The higher degree's larger h must still fit a periodic box (NeighborList::build's
  // condition: twice the interaction radius below the period, no skin on a fixed cloud). A
  // narrow periodic strip (the Couette and Poiseuille channels) keeps the degree it was set up
  // with rather than fail at the first neighbour search.
  if (!restart && s.approx.degree != scheme.approx.degree) {
    const Real radius = Kernel(scheme.approx.kernel, Dim).kappa() * ic.cloud.h.maxCoeff() *
                        s.effective_h_over_dx() / scheme.effective_h_over_dx();
    for (int k = 0; k < Dim; ++k)
      if (fc.box.periodic[k] && 2 * radius >= fc.box.length()[k]) {
        ctx.report() << scheme.approx.degree << " kept: degree " << s.approx.degree
                     << " (scheme.irregular_degree) needs h/dx " << s.effective_h_over_dx()
                     << ", whose support does not fit the periodic length " << fc.box.length()[k]
                     << " in direction " << k << " (widen the box, or set scheme.degree)\n";
        std::cerr << ctx.name << ": warning: irregular cloud, but MLS degree " << s.approx.degree
                  << " does not fit the periodic length in direction " << k << "; degree "
                  << scheme.approx.degree << " kept\n";
        return scheme;
      }
  }
  ctx.report() << s.approx.degree << " (scheme.irregular_degree)\n";
  // A restart point carries the h it was run with.
  if (!restart && s.approx.degree != scheme.approx.degree)
    ic.cloud.h *= s.effective_h_over_dx() / scheme.effective_h_over_dx();
  return s;
}

}  // namespace

template <int Dim>
InitialCloud<Dim> initial_cloud(const DriverContext& ctx, const FlowCase<Dim>& fc,
                                const SchemeSettings& scheme, const RestartPoint<Dim>* restart) {
  const Params& P = ctx.params;
  // Cloud: `resolution` particles across the reference length, square cells.
  const Index resolution = P.get_int("resolution");
  const Real dx = fc.reference_length / static_cast<Real>(resolution);
  LatticeSpec<Dim> spec;
  spec.box = fc.box;
  for (int k = 0; k < Dim; ++k)
    spec.n[k] = std::max<Index>(1, static_cast<Index>(std::llround(fc.box.length()[k] / dx)));
  spec.h_over_dx = scheme.effective_h_over_dx();
  spec.jitter = P.get_real("jitter");
  spec.seed = static_cast<std::uint64_t>(P.get_int("seed"));
  InitialCloud<Dim> ic;
  ic.dx = dx;
  ic.cloud = restart         ? restart->cloud
             : fc.make_cloud ? fc.make_cloud(dx, spec.h_over_dx)
                             : make_lattice(spec);
  ic.scheme = adapt_to_cloud(ctx, fc, scheme, ic, dx, restart != nullptr);
  // Measured, not guessed: the degree-1 viscous flux has an error floor on irregular clouds
  // (ns_manufactured, jitter 0.25: velocity 2.07e-3 at 48^2 and at 64^2, docs/viscous.md).
  // Degree-2 viscous gradients remove it (velocity order 2.73 over 48 -> 64).
  if (fc.physics.viscous() && spec.jitter > 0 && ic.scheme.effective_viscous_degree() < 2 &&
      ic.scheme.approx.gradient == GradientStrategy::mls)
    std::cerr << ctx.name << ": warning: MLS degree " << ic.scheme.effective_viscous_degree()
              << " viscous fluxes do not converge on a jittered cloud (jitter = " << spec.jitter
              << "); use --set scheme.viscous_degree=2 (or scheme.degree=2; docs/viscous.md)\n";
  for (Index i = 0; i < ic.cloud.size() && !restart; ++i)
    ic.cloud.U.col(i) = Euler<Dim>::to_conserved(fc.initial(ic.cloud.x.col(i)), fc.physics.gas);
  const std::string initial_from =
      P.is_declared("initial_from") ? P.get_string("initial_from") : std::string();
  if (!initial_from.empty() && !restart)
    interpolate_initial_state(initial_from, fc.box, ic.scheme, fc.physics.gas, ic.cloud,
                              ctx.report());
  ic.boundary = case_boundary(fc, ic.cloud, dx);
  return ic;
}

template <int Dim>
void resume_settings(IntegratorSettings& is, const RestartPoint<Dim>& restart, std::ostream& out) {
  if (is.fixed_dt <= 0) is.initial_dt = restart.last_dt;
  is.max_steps = std::max(1L, is.max_steps - restart.steps);
  out << "restart from " << restart.path << " snapshot " << restart.index
      << ": t = " << restart.time << ", step " << restart.steps << "\n";
}

template InitialCloud<2> initial_cloud<2>(const DriverContext&, const FlowCase<2>&,
                                          const SchemeSettings&, const RestartPoint<2>*);
template void resume_settings<2>(IntegratorSettings&, const RestartPoint<2>&, std::ostream&);
template InitialCloud<3> initial_cloud<3>(const DriverContext&, const FlowCase<3>&,
                                          const SchemeSettings&, const RestartPoint<3>*);
template void resume_settings<3>(IntegratorSettings&, const RestartPoint<3>&, std::ostream&);

}  // namespace mlsale
