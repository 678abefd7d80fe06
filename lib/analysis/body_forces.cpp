#include "analysis/body_forces.hpp"

#include <algorithm>

#include "analysis/probe.hpp"
#include "physics/euler.hpp"

namespace mlsale {

BodyForces::BodyForces(Boundary<2> body, const Box<2>& box, KernelType kernel, int degree,
                       Real h_over_dx, const IdealGas& gas, Real mu)
    : body_(std::move(body)),
      box_(box),
      W_(kernel, 2),
      degree_(std::max(1, degree)),
      h_over_dx_(h_over_dx),
      gas_(gas),
      mu_(mu) {}

Forces BodyForces::operator()(const ParticleSet<2>& s, std::vector<Real>* shear) const {
  const std::vector<Vec<2>>&bp = body_.point, &bn = body_.normal;
  const std::vector<Real>& bw = body_.weight;
  const Real lambda = -2.0 / 3.0 * mu_;
  Eigen::MatrixXd vals(3, s.size());
  for (Index i = 0; i < s.size(); ++i) {
    const auto q = Euler<2>::to_primitive(Euler<2>::State(s.U.col(i)), gas_);
    vals.col(i) << q[1], q[2], q[3];
  }
  Eigen::MatrixXd v, gr;
  interpolate_with_gradient_at<2>(s.x, s.h, box_, W_, degree_, vals, bp,
                                  std::vector<Real>(bp.size(), s.h[0]), v, gr);
  Forces f;
  const Real pen = 2 * h_over_dx_ / s.h[0];  // 2 / dx at the wall
  for (std::size_t q = 0; q < bp.size(); ++q) {
    const Index c = static_cast<Index>(q);
    const Vec<2> n = bn[q];
    Eigen::Matrix2d G;  // G(a, d) = d u_a / d x_d, with the wall value u = 0 imposed
    for (int a = 0; a < 2; ++a)
      for (int d = 0; d < 2; ++d) G(a, d) = gr(a * 2 + d, c) + pen * (0.0 - v(a, c)) * n[d];
    const Eigen::Matrix2d tau =
        mu_ * (G + G.transpose()) + lambda * G.trace() * Eigen::Matrix2d::Identity();
    f.pressure += bw[q] * v(2, c) * n;
    f.viscous -= bw[q] * tau * n;
    if (shear) shear->push_back(Vec<2>(-n[1], n[0]).dot(tau * n));
  }
  return f;
}

}  // namespace mlsale
