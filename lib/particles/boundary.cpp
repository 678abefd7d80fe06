#include "particles/boundary.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mlsale {

BoundaryType boundary_type_from_string(const std::string& name) {
  if (name == "slip_wall") return BoundaryType::slip_wall;
  if (name == "no_slip_wall") return BoundaryType::no_slip_wall;
  if (name == "inflow") return BoundaryType::inflow;
  if (name == "outflow") return BoundaryType::outflow;
  if (name == "far_field") return BoundaryType::far_field;
  throw ConfigError("unknown boundary type '" + name +
                    "'; choose one of slip_wall, no_slip_wall, inflow, outflow, far_field");
}

std::string to_string(BoundaryType t) {
  switch (t) {
    case BoundaryType::slip_wall:
      return "slip_wall";
    case BoundaryType::no_slip_wall:
      return "no_slip_wall";
    case BoundaryType::inflow:
      return "inflow";
    case BoundaryType::outflow:
      return "outflow";
    case BoundaryType::far_field:
      return "far_field";
  }
  return "?";
}

template <int Dim>
Real Boundary<Dim>::total_measure() const {
  Real s = 0;
  for (Real w : weight) s += w;
  return s;
}
template struct Boundary<1>;
template struct Boundary<2>;
template struct Boundary<3>;

Boundary<2> make_box_boundary(const Box<2>& box, Real spacing, Real h,
                              const std::array<BoundaryCondition<2>, 4>& side_bc) {
  Boundary<2> b;
  const Real g = 0.5 / std::sqrt(3.0);  // two-point Gauss on [-1/2, 1/2]
  for (int k = 0; k < 2; ++k) {
    if (box.periodic[k]) continue;
    const int t = 1 - k;  // tangential direction
    const Real L = box.hi[t] - box.lo[t];
    const Index nseg = std::max<Index>(1, static_cast<Index>(std::ceil(L / spacing - 1e-9)));
    const Real ds = L / static_cast<Real>(nseg);
    for (int side = 0; side < 2; ++side) {
      b.conditions.push_back(side_bc[2 * k + side]);
      const int c = static_cast<int>(b.conditions.size()) - 1;
      Vec<2> n = Vec<2>::Zero();
      n[k] = side == 0 ? -1.0 : 1.0;
      for (Index s = 0; s < nseg; ++s)
        for (Real off : {-g, g}) {
          Vec<2> x;
          x[k] = side == 0 ? box.lo[k] : box.hi[k];
          x[t] = box.lo[t] + (static_cast<Real>(s) + 0.5 + off) * ds;
          b.point.push_back(x);
          b.normal.push_back(n);
          b.weight.push_back(0.5 * ds);
          b.condition.push_back(c);
          b.h.push_back(h);
        }
    }
  }
  return b;
}

}  // namespace mlsale
